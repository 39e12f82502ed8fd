#!/usr/bin/env bash
# Opens Adaptive Mesh Studio on the bundled generated sample picture, meshed at start with the
# default parameters (the tetrahedral sample is resources/samples/box-bad-cells.mesh: File > Open).
# Without a display it runs under a virtual X server, saves a screenshot and says where.
# Builds amesh-studio first (release preset) when no build exists.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
studio=""
for preset in release dev; do
  if [[ -x build/$preset/app/amesh-studio ]]; then studio=build/$preset/app/amesh-studio; break; fi
done
if [[ -z "$studio" ]]; then
  cmake --preset release >/dev/null
  cmake --build --preset release --target amesh-studio -j "$(nproc)"
  studio=build/release/app/amesh-studio
fi
args=(resources/samples/shapes.png --create-mesh --select 2 --colour-by image "$@")
if [[ -n "${DISPLAY:-}" ]]; then
  exec "$studio" "${args[@]}"
fi
shot="$PWD/build/studio-screenshot.png"
xvfb-run -a -s "-screen 0 1920x1080x24" "$studio" "${args[@]}" --screenshot "$shot" --quit
echo "No display: the studio ran under Xvfb; its window is in $shot"
