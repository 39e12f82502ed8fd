#!/usr/bin/env bash
# The Debian package from this build tree (issue 14.1): built with CPack, checked by lintian (no
# errors), installed with apt, used as installed (amesh --version, amesh quality on a shipped
# sample, the Python module, the MIME type and its default application, the studio under Xvfb to a
# screenshot), then removed. Needs root (CI runs as root) and the packages of debian-packages.txt.
# usage: test_package.sh BUILD_DIR
set -euo pipefail
build=$(cd "$1" && pwd)
work=$(mktemp -d)
installed=0
cleanup() {
  if [ "$installed" = 1 ]; then apt-get remove -y -q amesh-studio >/dev/null 2>&1 || true; fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "test_package: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || fail "needs root to install the package (run as root, as CI does)"
if dpkg-query -W -f='${Status}' amesh-studio 2>/dev/null | grep -q "install ok installed"; then
  fail "amesh-studio is already installed on this machine; remove it first (apt-get remove amesh-studio)"
fi

echo "== cpack"
(cd "$build" && cpack -G DEB -B "$work/out" >"$work/cpack.log" 2>&1) || { cat "$work/cpack.log"; fail "cpack failed"; }
deb=$(ls "$work"/out/amesh-studio_*.deb)
dpkg-deb --info "$deb" | sed -n '/Package:/,$p'
dpkg-deb --field "$deb" Depends | grep -q "libvtk9" || fail "Depends lacks the VTK library (dpkg-shlibdeps did not run?)"

echo "== lintian"
lintian --fail-on error --tag-display-limit 0 "$deb" | tee "$work/lintian.txt" || fail "lintian reports errors"
grep -q "^E:" "$work/lintian.txt" && fail "lintian reports errors"

echo "== install"
DEBIAN_FRONTEND=noninteractive apt-get install -y -q "$deb" >"$work/apt.log" 2>&1 || { cat "$work/apt.log"; fail "apt could not install $deb"; }
installed=1
cd "$work"
# The programs find their worker and plugins next to themselves (the build tree's copies would
# hide a package that lacks them): the package must hold all three.
for f in /usr/lib/amesh/amesh-worker /usr/lib/amesh/libamesh_vtu.so /usr/lib/amesh/libamesh_oiio.so \
  /usr/lib/amesh/libamesh_netgen.so /usr/lib/amesh/libamesh_gmsh.so /usr/bin/amesh /usr/bin/amesh-studio; do
  dpkg -L amesh-studio | grep -qx "$f" || fail "the package lacks $f"
done
env -u PYTHONPATH /usr/bin/amesh --version | grep -q "amesh" || fail "amesh --version"
sample=/usr/share/amesh-studio/samples/box-bad-cells.mesh
/usr/bin/amesh quality "$sample" --json >quality.json || fail "amesh quality on the installed sample"
grep -q '"cells"' quality.json || fail "amesh quality printed no cells"
/usr/bin/amesh remesh "$sample" -o remeshed.vtu --quiet >/dev/null || fail "amesh remesh (the installed engine worker)"
# The engine plugins as installed (no run path: the worker opens nglib by its path).
/usr/bin/amesh hull "$sample" -o hull.off >/dev/null || fail "amesh hull on the installed sample"
for engine in netgen gmsh; do
  /usr/bin/amesh remesh hull.off -o "$engine.vtu" --engine "$engine" --quiet >/dev/null || fail "amesh remesh --engine $engine (the installed plugin)"
done
man -l /usr/share/man/man1/amesh.1.gz >/dev/null 2>&1 || fail "the installed manual page does not format"
env -u PYTHONPATH /usr/bin/python3 -c "
import amesh, sys
assert amesh.__file__.startswith('/usr/lib/python3/dist-packages/'), amesh.__file__
m = amesh.read('$sample')
r, report = amesh.remesh(m)
assert r.cell_count > 0 and report['engine'] == 'tetgen'
mesh, rep = amesh.mesh_image('/usr/share/amesh-studio/samples/shapes.png')
assert rep['vertices'] == mesh.vertex_count
" || fail "the installed Python module"
# The copyright file carries the full AGPL-3.0 text: every section 0-17 in order and the FSF
# text's 5,535 words (checked word for word against the copy in Debian's jbig2dec copyright file).
/usr/bin/python3 - <<'PY' || fail "the copyright file does not hold the full AGPL text"
import re
text = open("/usr/share/doc/amesh-studio/copyright").read()
agpl = text[text.index("GNU AFFERO GENERAL PUBLIC LICENSE"):]
words = [w for w in agpl.split() if w != "."]
assert len(words) == 5535, len(words)
sections = [int(n) for n in re.findall(r"^ +(\d+)\. [A-Z]", agpl, re.M)]
assert sections[:18] == list(range(18)), sections
flat = " ".join(words)
assert "END OF TERMS AND CONDITIONS" in flat and "How to Apply These Terms to Your New Programs" in flat
PY
desktop-file-validate /usr/share/applications/io.github.amesh.Studio.desktop || fail "desktop file"
appstreamcli validate --no-net /usr/share/metainfo/io.github.amesh.Studio.metainfo.xml || fail "AppStream metadata"
type=$(xdg-mime query filetype "$sample")
[ "$type" = "model/vnd.amesh.medit" ] || fail "the sample's MIME type is '$type'"
app=$(xdg-mime query default "$type")
[ "$app" = "io.github.amesh.Studio.desktop" ] || fail "the default application for $type is '$app'"

echo "== the installed studio"
HOME="$work" XDG_CONFIG_HOME="$work/config" timeout 120 xvfb-run -a -s "-screen 0 1280x800x24" \
  /usr/bin/amesh-studio "$sample" --screenshot "$work/studio.png" --quit || fail "the installed studio"
[ -s studio.png ] || fail "no screenshot"
colours=$(identify -format "%k" studio.png)
[ "$colours" -gt 50 ] || fail "the screenshot has only $colours colours"
cp studio.png "$build/package-studio.png"

echo "== remove"
apt-get remove -y -q amesh-studio >/dev/null
installed=0
[ ! -e /usr/bin/amesh ] || fail "amesh is still there after removal"
echo "test_package: passed ($deb; screenshot in $build/package-studio.png)"
