#include "cli/progress_line.h"

#include <cstdio>
#include <memory>
#include <string>

namespace amesh::cli {
namespace {

std::unique_ptr<Progress> g_progress;
bool g_drawn = false;

}  // namespace

void enable_progress_line(bool on) {
  if (!on) {
    g_progress.reset();
    return;
  }
  g_progress = std::make_unique<Progress>([](const std::string& stage, double fraction) {
    if (fraction < 0) {
      std::fprintf(stderr, "\r\033[Kamesh: %s ...", stage.c_str());
    } else {
      std::fprintf(stderr, "\r\033[Kamesh: %s  %3d %%", stage.c_str(), static_cast<int>(fraction * 100.0 + 0.5));
    }
    std::fflush(stderr);
    g_drawn = true;
  });
}

Progress* progress_line() { return g_progress.get(); }

void end_progress_line() {
  if (!g_drawn) return;
  std::fprintf(stderr, "\r\033[K");
  std::fflush(stderr);
  g_drawn = false;
}

}  // namespace amesh::cli
