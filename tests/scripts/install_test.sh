#!/usr/bin/env bash
# cmake --install into a temporary prefix, then, with the source and build trees hidden (a
# private mount namespace lays an empty tmpfs over them), runs the two example blocks of
# docs/plugins.md as they are written: the example plug-in built with find_package(turnlab), run
# with --planner-lib and rendered; built with pkg-config and run in a study; then the installed
# Python module runs and renders.
# Usage: install_test.sh SOURCE_DIR BUILD_DIR
set -euo pipefail
src=$(realpath "$1")
build=$(realpath "$2")
tmp=$(mktemp -d /tmp/turnlab_install.XXXXXX)
trap 'rm -rf "$tmp"' EXIT

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
if grep -rlIF -e "$src" -e "$build" "$tmp/prefix/include" "$tmp/prefix/lib" "$tmp/prefix/share"; then
  echo "FAIL: the installed files above name the source or build tree" >&2
  exit 1
fi

# the shell block after "<!-- test: NAME -->" in docs/plugins.md
block() {
  awk -v marker="<!-- test: $1 -->" '
    $0 == marker { found = 1; next }
    found == 1 && /^```sh/ { found = 2; next }
    found == 2 && /^```$/ { exit }
    found == 2 { print }' "$src/docs/plugins.md"
}
for name in find_package pkg-config; do
  block "$name" > "$tmp/$name.sh"
  test -s "$tmp/$name.sh" || { echo "FAIL: no block '$name' in docs/plugins.md" >&2; exit 1; }
done

cat > "$tmp/inner.sh" << 'INNER'
set -euo pipefail
tmp=$1
export PREFIX=$tmp/prefix
test ! -e "$2/docs/plugins.md" || { echo "FAIL: the source tree is still visible" >&2; exit 1; }
mkdir "$tmp/a" "$tmp/b"
(cd "$tmp/a" && bash -euo pipefail "$tmp/find_package.sh")
grep -q '"name": "window"' "$tmp/a/window/run/summary.json"
grep -q '"status": "completed"' "$tmp/a/window/run/summary.json"
test -s "$tmp/a/window/run/video.mp4"
(cd "$tmp/b" && bash -euo pipefail "$tmp/pkg-config.sh")
grep -q ',plugin,' "$tmp/b/window_vs_gap/results.csv"
if grep -q ',error,' "$tmp/b/window_vs_gap/results.csv"; then exit 1; fi
# the Python module from the prefix: a run, and its video through the installed binary
packages=$(echo "$PREFIX"/lib*/python3/dist-packages)
if [ -d "$packages/turnlab" ]; then  # built with TURNLAB_BUILD_PYTHON
(cd "$tmp" && PYTHONPATH=$packages /usr/bin/python3 -c "
import turnlab
run = turnlab.run('embedded:low_flow', planner='gap', out='pyrun')
assert run.status == 'completed', run.summary['message']
turnlab.render('pyrun', 'pyrun/video.mp4', size='320x180', fps=5)")
test -s "$tmp/pyrun/video.mp4"
fi
echo "docs/plugins.md examples and the Python module ran from the prefix alone"
INNER

hide="mount -t tmpfs tmpfs '$src'"
case "$build/" in "$src"/*) ;; *) hide="$hide && mount -t tmpfs tmpfs '$build'" ;; esac
if unshare --mount --propagation private true 2> /dev/null; then
  unshare --mount --propagation private bash -c "$hide && exec bash '$tmp/inner.sh' '$tmp' '$src'"
else  # no mount namespace (an unprivileged container): the grep above stands in
  echo "note: cannot hide the source tree here (no mount namespace); building beside it"
  sed -i '/the source tree is still visible/d' "$tmp/inner.sh"
  bash "$tmp/inner.sh" "$tmp" "$src"
fi
