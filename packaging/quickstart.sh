#!/usr/bin/env bash
# Fresh Debian 12 machine -> a working amesh: installs the missing packages, builds the release
# preset and prints the quality report of the bundled generated sample mesh.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
packaging/install-deps.sh
cmake --preset release
cmake --build --preset release --target amesh
echo
echo "== amesh quality resources/samples/box-bad-cells.mesh"
build/release/cli/amesh quality resources/samples/box-bad-cells.mesh
echo
echo "amesh is at build/release/cli/amesh (amesh --help lists the commands)"
