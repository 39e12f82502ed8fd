#!/usr/bin/env bash
# Builds the Debian package amesh-studio: packaging/build-deb.sh [PRESET] (default: release).
# The package lands in build/<preset>/package/amesh-studio_<version>-1_<arch>.deb; install it with
#   sudo apt install ./build/release/package/amesh-studio_*.deb
# Installed under /usr: bin/amesh, bin/amesh-studio, lib/amesh/ (engine worker, image plugin),
# the Python module in lib/python3/dist-packages/amesh, the desktop entry, MIME types, icon,
# AppStream metadata, manual pages, bash completion and the samples in share/amesh-studio/samples.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
preset=${1:-release}
cmake --preset "$preset" -DCMAKE_INSTALL_PREFIX=/usr
cmake --build --preset "$preset" -j "$(nproc)"
(cd "build/$preset" && cpack -G DEB)
ls -l build/"$preset"/package/*.deb
