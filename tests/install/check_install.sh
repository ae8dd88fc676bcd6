#!/bin/sh
# check_install.sh BUILD_DIR SOURCE_DIR: installs the build into a fresh prefix and uses it the way
# a user would (issue 13): the files are where docs/library.md says; no source or build path is
# compiled into the programs; a project of its own finds the package (find_package(fgc)), links
# fgc::fgc and runs an online compensator update; the prefix still works after it is moved, and
# its `fgc demo` runs from a folder outside the source tree on the installed data and scripts.
set -eu
build=$(cd "$1" && pwd)
src=$(cd "$2" && pwd)
work=$(mktemp -d "${TMPDIR:-/tmp}/fgc-install.XXXXXX")
trap 'rm -rf "$work"' EXIT
fail() { echo "check_install: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$work/prefix" >"$work/install.log" || {
  cat "$work/install.log"; fail "cmake --install failed"; }
p="$work/prefix"
for f in bin/fgc lib/fgc/libfgc_media.so lib/cmake/fgc/fgcConfig.cmake \
  lib/cmake/fgc/fgcConfigVersion.cmake lib/cmake/fgc/fgcTargets.cmake \
  include/fgc/compensator.h include/fgc/analysis/attitude.h include/fgc/model/robot_model.h \
  include/fgc/util/status.h include/fgc/vision/apriltag_tracker.h include/fgc/calib/identify.h \
  share/fgc/robots/ef1.yaml share/fgc/scenes/two_tags.yaml share/fgc/plots/calib_fit.py; do
  [ -f "$p/$f" ] || fail "$f: not installed"
done
[ -z "$(find "$p/include" -name '*.cpp')" ] || fail "sources installed under include/"
for lib in model vision calib util fgc analysis; do
  ls "$p"/lib/libfgc_$lib.* >/dev/null 2>&1 || fail "lib/libfgc_$lib: not installed"
done

# No path of this machine's trees in what is installed to run.
for f in "$p/bin/fgc" "$p"/lib/*.so* "$p/lib/fgc/libfgc_media.so"; do
  [ -f "$f" ] || continue
  for tree in "$src" "$build"; do
    if grep -q -F -a "$tree" "$f"; then
      fail "$f contains the path $tree: $(strings "$f" | grep -F "$tree" | head -3)"
    fi
  done
done

version=$("$p/bin/fgc" --version)
echo "$version" | grep -Eq '^fgc [0-9]+\.[0-9]+\.[0-9]+ \(git [0-9a-f]{12}(-dirty)?|unknown\)' ||
  fail "fgc --version: expected 'fgc X.Y.Z (git REVISION)', got '$version'"

# A user's project against the prefix.
cmake -S "$src/tests/install/consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$p" \
  -DCMAKE_BUILD_TYPE=Release >"$work/consumer.log" 2>&1 || {
  cat "$work/consumer.log"; fail "the consumer project does not configure"; }
cmake --build "$work/consumer" >>"$work/consumer.log" 2>&1 || {
  cat "$work/consumer.log"; fail "the consumer project does not build"; }
"$work/consumer/consumer" || fail "the consumer's online update failed"

# Moved prefix, run from elsewhere, no environment pointing back at the trees.
mv "$p" "$work/moved"
mkdir "$work/elsewhere"
cd "$work/elsewhere"
env -u FGC_DATA_DIR -u FGC_SCRIPTS_DIR -u FGC_MEDIA_LIBRARY FGC_NO_PROGRESS=1 \
  "$work/moved/bin/fgc" demo --out demo >"$work/demo.log" 2>&1 || {
  tail -30 "$work/demo.log"; fail "the installed fgc demo failed"; }
[ -f demo/summary.json ] || fail "demo/summary.json missing"
grep -q '"tool_version"' demo/summary.json || fail "demo/summary.json has no provenance"
grep -q 'provenance:' demo/chain/fitted_robot.yaml 2>/dev/null ||
  grep -rq 'provenance:' demo --include=fitted_robot.yaml || fail "no fitted robot records its provenance"
ls demo/*.png >/dev/null 2>&1 || ls demo/*/*.png >/dev/null 2>&1 || fail "the demo drew no figure"
# The Python package of the moved prefix finds its data there.
site=$(find "$work/moved/lib" -path '*-packages/fgc/__init__.py' 2>/dev/null | head -1)
if [ -n "$site" ]; then
  # Debian's interpreter (numpy, as scripts/setup installs it), not a pyenv one first on PATH.
  py=python3
  [ -x /usr/bin/python3 ] && py=/usr/bin/python3
  env -u FGC_DATA_DIR PYTHONPATH="$(dirname "$(dirname "$site")")" "$py" -c "
import os, fgc
d = fgc.data_dir()
assert d.startswith('$work/moved/'), d
r = fgc.load_robot(d + '/robots/ef1.yaml')
print('python: fgc', fgc.__version__, 'data', d)" || fail "the installed Python package does not work"
fi
echo "ok: installed, consumer built and ran, moved prefix ran fgc demo ($version)"
