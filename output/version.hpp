// The version of this build, as written to summary.json `version`.
#pragma once

namespace snake::io {

/// "<project version> (<git describe of the source tree at configure time>)", e.g.
/// "0.1 (4342d2f)", or only the project version when the tree is not a git checkout.
const char* version();

}  // namespace snake::io
