// Whether the ffmpeg program is there: `--video` is refused before the run without it (exit 2),
// and render/video_stream.hpp pipes the frames into it while the run goes on.
#pragma once

namespace snake::render {

/// True if an executable `ffmpeg` is on PATH.
bool ffmpeg_available();

}  // namespace snake::render
