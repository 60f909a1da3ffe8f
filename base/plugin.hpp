// Optional parts of snakesim loaded when a run needs them (dlopen): the renderer (OSMesa and
// through it LLVM), the mesh reader (assimp), the sweep's MPI transport (Open MPI). The
// command line does not link them, so `snakesim --help`, `validate` and a run without frames
// load none of them (README, "Start-up").
//
// A plugin NAME is the shared object `snakesim_NAME.so`, looked for (first found wins) in
//   $SNAKESIM_PLUGIN_DIR (when set),
//   the folder of the binary that holds this code (the executable, or a plugin), and
//   that folder's ../LIBDIR/snakesim/ (the installed layout: bin/snakesim, lib/snakesim/).
#pragma once

#include <string>

namespace snake::io {

/// The address of `symbol` in plugin `name`, loaded once and never unloaded; nullptr with
/// `error` naming the plugin, where it was looked for and dlopen's message.
void* plugin_symbol(const std::string& name, const char* symbol, std::string& error);

}  // namespace snake::io
