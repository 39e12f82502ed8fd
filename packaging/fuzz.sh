#!/usr/bin/env bash
# Runs every libFuzzer target of the fuzz preset for SECONDS each (default 30) on seed corpora
# made from the project's samples, the shared data and (when build/dev exists) small meshes the
# amesh CLI writes in every format. Prints one line per target: executions per second, coverage
# (libFuzzer's cov/ft counters) and the corpus size; fails on the first finding, leaving the
# crashing input in build/fuzz/findings/.
#   packaging/fuzz.sh [SECONDS]   explore: each target for SECONDS (default 30), every reader
#   packaging/fuzz.sh --ci         the CI run: fixed seed and a fixed number of runs per target
#                                  (deterministic)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
ci=0
seconds=30
if [ "${1:-}" = "--ci" ]; then ci=1; else seconds=${1:-30}; fi
cmake --preset fuzz >/dev/null
cmake --build --preset fuzz -j "$(nproc)"
work=build/fuzz/run
rm -rf "$work"
mkdir -p "$work/seeds" build/fuzz/findings
# Seeds: small meshes in every format from the CLI of the dev build, if it is there.
if [ -x build/dev/cli/amesh ]; then
  build/dev/cli/amesh generate box --n 2 -o "$work/seeds/box.vtu" >/dev/null
  build/dev/cli/amesh generate square --n 3 -o "$work/seeds/square.vtu" >/dev/null
  build/dev/cli/amesh hull "$work/seeds/box.vtu" -o "$work/seeds/hull.vtu" >/dev/null
  for f in box square hull; do
    for to in vtk msh2 msh msh2-binary msh4-binary mesh node ply-ascii ply stl-ascii stl; do
      ext=${to%%-*}; ext=${ext/msh[24]/msh}
      build/dev/cli/amesh convert "$work/seeds/$f.vtu" "$work/seeds/$f-$to.$ext" --to "$to" >/dev/null 2>&1 || true
    done
    build/dev/cli/amesh convert "$work/seeds/$f.vtu" "$work/seeds/$f.off" >/dev/null 2>&1 || true
    build/dev/cli/amesh convert "$work/seeds/$f.vtu" "$work/seeds/$f.obj" >/dev/null 2>&1 || true
  done
fi
# Seeds for the 3D image readers: small volumes in every format (plain and compressed).
python3 - "$work/seeds" <<'PY'
import gzip, struct, sys, zlib
out = sys.argv[1]
data = bytes((i * 37) % 256 for i in range(4 * 3 * 2))
def inr(keys, payload):
    h = "#INRIMAGE-4#{\n" + keys
    h += "\n" * (256 - len(h) % 256 - 4) + "##}\n"
    return h.encode() + payload
plain = inr("XDIM=4\nYDIM=3\nZDIM=2\nVDIM=1\nTYPE=unsigned fixed\nPIXSIZE=8 bits\nCPU=decm\nVX=0.5\nVY=1\nVZ=2\n", data)
open(out + "/v.inr", "wb").write(plain)
open(out + "/vgz.inr", "wb").write(gzip.compress(plain))
words = struct.pack("<24h", *range(24))
open(out + "/s.inr", "wb").write(inr("XDIM=4\nYDIM=3\nZDIM=2\nTYPE=signed fixed\nPIXSIZE=16 bits\nCPU=sun\n", struct.pack(">24h", *range(24))))
h = bytearray(352)
struct.pack_into("<i", h, 0, 348)
struct.pack_into("<8h", h, 40, 4, 4, 3, 2, 2, 1, 1, 1)
struct.pack_into("<hh", h, 70, 4, 16)
struct.pack_into("<4f", h, 76, 1, 0.5, 1, 2)
struct.pack_into("<f", h, 108, 352)
struct.pack_into("<ff", h, 112, 1, 0)
struct.pack_into("<h", h, 252, 1)
struct.pack_into("<3f", h, 268, 1, 2, 3)
h[344:348] = b"n+1\0"
nii = bytes(h) + words + words
open(out + "/v.nii", "wb").write(nii)
open(out + "/vgz.nii", "wb").write(gzip.compress(nii))
head = "ObjectType = Image\nNDims = 3\nDimSize = 4 3 2\nElementSpacing = 0.5 1 2\nOffset = 1 2 3\nElementType = MET_SHORT\n"
open(out + "/v.mha", "wb").write((head + "ElementDataFile = LOCAL\n").encode() + words)
open(out + "/z.mha", "wb").write((head + "CompressedData = True\nElementDataFile = LOCAL\n").encode() + zlib.compress(words))
nh = "NRRD0004\ntype: short\ndimension: 3\nsizes: 4 3 2\nspace directions: (0.5,0,0) (0,1,0) (0,0,2)\nspace origin: (1,2,3)\nendian: little\n"
open(out + "/v.nrrd", "wb").write((nh + "encoding: raw\n\n").encode() + words)
open(out + "/z.nrrd", "wb").write((nh + "encoding: gzip\n\n").encode() + gzip.compress(words))
open(out + "/t.nrrd", "wb").write((nh + "encoding: ascii\n\n" + " ".join(str(i) for i in range(24))).encode())
PY
shared=../shared/data
status=0
# Third-party leaks on error paths (OpenImageIO's error strings, VTK's XML reader) are known.
export LSAN_OPTIONS="suppressions=$PWD/tests/lsan.supp:print_suppressions=0"
for target in build/fuzz/fuzz/fuzz_*; do
  name=$(basename "$target")
  ext=${name#fuzz_}
  budget=(-max_total_time="$seconds")
  if [ $ci = 1 ]; then
    runs=60000
    [ "$ext" = vtu ] && runs=20000  # VTK's XML reader: about 1,100 runs per second
    [ "$ext" = png ] && runs=300
    [ "$ext" = image_mesh ] && runs=3000
    budget=(-seed=1 -runs=$runs)
  fi
  corpus="$work/corpus_$ext"
  mkdir -p "$corpus"
  # Every seed file with this extension (small ones: the fuzzer mutates them), and the samples.
  # (head closes the pipe early: the pipeline's status is not the script's business)
  { find "$work/seeds" resources/samples "$shared" -type f -name "*.$ext" -size -200k 2>/dev/null | head -n 40 |
    while read -r f; do cp "$f" "$corpus/"; done; } || true
  if [ "$ext" = image_mesh ]; then
    # Seeds: a 4 x 4 two-colour image (fill) and a 6 x 3 one with transparency (holes, classes).
    printf '\x03\x03\x04\x00\x00\x00\x00\x00\xff\x00\x00\xff\x00\x00\xff\xff' >"$corpus/two_colours"
    printf '\x05\x02\x08\x01\x0d\x02\x00\x00\x10\x20\x30\x00\xf0\xe0\xd0\xff\x80\x80\x80\x80' >"$corpus/transparent"
    # And the error-driven strategy: an 8 x 8 image, a budget of 17 vertices (and a PSNR target).
    printf '\x07\x07\x00\x00\x60\x00\x10\x00\x10\x90\x30\xff\xf0\x20\xd0\xff\x80\x40\x00\xff' >"$corpus/error_budget"
    printf '\x07\x07\x00\x00\xc0\x80\x19\x00\x10\x90\x30\xff\xf0\x20\xd0\xff\x80\x40\x00\xff' >"$corpus/error_psnr"
    # Both under a 20-degree minimum angle (pixels chosen on the quality mesh): 24 x 20, 60 vertices, 30 dB.
    printf '\x17\x13\x00\x00\x62\x00\x3b\x00\x10\x90\x30\xff\xf0\x20\xd0\xff\x80\x40\x00\xff\x22\x33\x44\xff' >"$corpus/error_angle_budget"
    printf '\x17\x13\x00\x00\xe2\x00\x19\x00\x10\x90\x30\xff\xf0\x20\xd0\xff\x80\x40\x00\xff\x22\x33\x44\xff' >"$corpus/error_angle_psnr"
  fi
  log="$work/$name.log"
  # VTK's XML reader allocates what a (compressed) header claims before it reads the data; that
  # is VTK's code, not ours: its target gets room for it (see docs/testing.md, Robustness and fuzzing).
  # VTK's XML reader also leaks its arrays when it gives up on a corrupt file (frames in
  # libvtkCommonCore only, which no suppression can tell from ours): no leak checks there.
  # (LeakSanitizer's check at exit too: libFuzzer's -detect_leaks=0 covers only the runs.)
  limit=1024
  leaks=1
  [ "$ext" = vtu ] && limit=4096 && leaks=0
  if ! ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=$leaks" "$target" "$corpus" "${budget[@]}" -detect_leaks=$leaks -rss_limit_mb=$((limit + 2048)) -malloc_limit_mb=$limit -max_len=65536 -timeout=10 \
       -artifact_prefix=build/fuzz/findings/"$name"- -print_final_stats=1 >"$log" 2>&1; then
    echo "$name: FINDING (see $log and build/fuzz/findings/)"
    tail -n 30 "$log"
    status=1
    continue
  fi
  execs=$(grep -o 'stat::average_exec_per_sec: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  cov=$(grep -o 'cov: [0-9]* ft: [0-9]*' "$log" | tail -n 1 || echo "cov: ?")
  echo "$name: ${budget[*]}, $execs exec/s, $cov, corpus $(ls "$corpus" | wc -l) files"
done
exit $status
