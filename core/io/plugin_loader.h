// Opening the project's plugins (lib/amesh/libamesh_*.so): OpenImageIO and VTK's XML I/O stay out
// of the programs until a file needs them (see image_plugin.h, vtu_plugin.h).
#pragma once

#include <functional>
#include <string>

namespace amesh::io {

// dlopen's the first of: $AMESH_PLUGIN_DIR/<file> (only there, when the variable is set);
// ../lib/amesh/<file> next to the running program (the build tree's build/<preset>/lib/amesh, an
// installation's lib/amesh); the build tree's and the configured installation's lib/amesh.
// Returns the address of `symbol` in the first candidate that `accept` (given that address)
// accepts, e.g. by the plugin's version and layout; a rejected one is closed and the search goes
// on. The plugin stays loaded for the life of the process. Null, with `why` listing what was
// tried, when none is accepted.
// `own_symbols_first` opens it with RTLD_DEEPBIND: the plugin and its libraries use their own
// definitions before the program's (Gmsh carries its own TetGen, which the worker's TetGen 1.5
// would otherwise replace, and Gmsh crashes in it). Ignored under AddressSanitizer, which
// refuses RTLD_DEEPBIND.
void* open_plugin(const std::string& file, const char* symbol, const std::function<bool(void*)>& accept,
                  std::string& why, bool own_symbols_first = false);

}  // namespace amesh::io
