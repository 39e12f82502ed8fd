#!/usr/bin/env bash
# Fresh Debian 12 machine -> the whole test suite: installs the missing packages, checks the
# formatting of the C++ sources (packaging/check-format.sh), then builds and
# runs every test twice, in the dev preset and under AddressSanitizer + UBSan (asan preset), then
# every reader's fuzz target for a fixed number of runs (fuzz preset).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
packaging/install-deps.sh
# Formatting first: a file off .clang-format fails the run in seconds, before any build.
packaging/check-format.sh
jobs=$(nproc)
for preset in dev asan; do
  echo "== preset $preset"
  cmake --preset "$preset"
  cmake --build --preset "$preset" -j "$jobs"
  # GUI tests (when present) need a display: run everything under a virtual X server.
  xvfb-run -a -s "-screen 0 1920x1080x24" ctest --preset "$preset" -j "$jobs"
done
# The readers under libFuzzer (clang, ASan + UBSan): a fixed seed and number of runs per target.
echo "== fuzz"
packaging/fuzz.sh --ci
