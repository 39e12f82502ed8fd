#include "core/io/plugin_loader.h"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace amesh::io {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> plugin_dirs() {
  if (const char* env = std::getenv("AMESH_PLUGIN_DIR"); env && *env) return {fs::path(env)};
  std::vector<fs::path> dirs;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) dirs.push_back(exe.parent_path().parent_path() / "lib" / "amesh");
#ifdef AMESH_PLUGIN_BUILD_DIR
  dirs.emplace_back(AMESH_PLUGIN_BUILD_DIR);
#endif
#ifdef AMESH_PLUGIN_INSTALL_DIR
  dirs.emplace_back(AMESH_PLUGIN_INSTALL_DIR);
#endif
  return dirs;
}

}  // namespace

void* open_plugin(const std::string& file, const char* symbol, const std::function<bool(void*)>& accept,
                  std::string& why, bool own_symbols_first) {
  why.clear();
  for (const fs::path& dir : plugin_dirs()) {
    const fs::path candidate = dir / file;
    std::error_code ec;
    if (!fs::exists(candidate, ec)) {
      why += "\n  " + candidate.string() + ": not there";
      continue;
    }
    int flags = RTLD_NOW | RTLD_LOCAL;
#if !defined(__SANITIZE_ADDRESS__)
    if (own_symbols_first) flags |= RTLD_DEEPBIND;
#endif
    void* handle = dlopen(candidate.c_str(), flags);
    if (!handle) {
      const char* e = dlerror();
      why += "\n  " + candidate.string() + ": " + (e ? e : "cannot be opened");
      continue;
    }
    void* entry = dlsym(handle, symbol);
    if (entry && accept(entry)) {
      why.clear();
      return entry;
    }
    why += "\n  " + candidate.string() +
           (entry ? ": another version or build of the plugin" : std::string(": has no ") + symbol);
    dlclose(handle);
  }
  return nullptr;
}

}  // namespace amesh::io
