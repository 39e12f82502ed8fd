#!/usr/bin/env bash
# Regenerates the pictures in docs/ under a virtual X server: the studio's image-meshing panel on
# a real image, the quality view of a tetrahedral mesh with sliver highlights and its histograms,
# the Cells table sorted by shape, the Hull panel with the box's boundary and region interfaces, the clipping view, and two image-meshing results drawn by `amesh render`.
# Needs a build (BUILD=build/release by default) and ../shared/data.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${BUILD:-build/release}
data=../shared/data
studio=$build/app/amesh-studio
amesh=$build/cli/amesh
export XDG_CONFIG_HOME=$(mktemp -d)  # no settings from earlier sessions
run() { xvfb-run -a -s "-screen 0 1920x1080x24" "$studio" --size 1600x1000 "$@" --quit; }
run "$data/images/tux_lewing_logo.png" --threshold 6 --panel image --screenshot docs/studio-image-meshing.png
run resources/samples/box-bad-cells.mesh --colour-by quality --highlight-classes sliver,needle,cap --min-degree 60 \
  --panel quality --screenshot docs/studio-quality.png
run resources/samples/box-bad-cells.mesh --colour-by quality --highlight-classes sliver,needle,cap --min-degree 60 \
  --chart cells --sort-cells shape --panel quality --screenshot docs/studio-cells.png
run resources/samples/box-bad-cells.mesh --hull both --select 1 --panel hull --screenshot docs/studio-hull.png
run "$data/meshes/tet/elephant.1.node" --colour-by class --clip x:0.45 --view +x --panel quality --screenshot docs/studio-clipping.png
run "$data/volumes/liver.inr.gz" --create-mesh --select 1 --panel volume --clip x:0.5 --screenshot docs/studio-volume.png
tmp=$(mktemp -d)
"$amesh" remesh resources/samples/box-bad-cells.mesh -o "$tmp/box-remeshed.vtu" --radius-edge 1.5 >/dev/null
run resources/samples/box-bad-cells.mesh "$tmp/box-remeshed.vtu" --colour-by quality --compare 1,2 --panel quality \
  --screenshot docs/studio-compare.png
"$amesh" image "$data/images/tux_lewing_logo.png" -o "$tmp/tux.vtu" --mode holes >/dev/null
"$amesh" render "$tmp/tux.vtu" -o docs/tux-mesh.png --size 700 --edges
"$amesh" image "$data/images/BrainT1Slice.png" -o "$tmp/head.vtu" --threshold 8 >/dev/null
"$amesh" render "$tmp/head.vtu" -o docs/head-mesh.png --size 600 --edges
rm -rf "$tmp"
echo "docs/: $(ls docs/*.png | tr '\n' ' ')"
