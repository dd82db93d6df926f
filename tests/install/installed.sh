#!/usr/bin/env bash
# installed.sh BUILD SOURCE: installs BUILD into a temporary folder's stage, moves the
# prefix to moved/usr there, and runs the installed programs there with the source and build trees
# out of reach: each runs in a mount namespace where both are covered by an empty tmpfs
# (unshare; where that is not allowed the trees stay, and the paths the programs report
# are checked to lie inside the moved prefix all the same).
set -euo pipefail
build=$(realpath "$1") source=$(realpath "$2")
fail() { echo "FAIL: $*" >&2; exit 1; }

# Outside both trees (they are hidden below).
work=$(realpath "$(mktemp -d "${TMPDIR:-/tmp}/mpml3d-install.XXXXXX")")
trap 'rm -rf "$work"' EXIT
case "$work" in "$source"/*|"$build"/*) fail "the temporary folder $work is inside a tree" ;; esac
cmake --install "$build" --prefix "$work/stage" >/dev/null
mkdir -p "$work/moved"
mv "$work/stage" "$work/moved/usr"
prefix=$work/moved/usr
data=$prefix/share/mpml3d-studio

hide=()
if unshare -rm true 2>/dev/null; then
  hide=(unshare -rm sh -c 'mount -t tmpfs tmpfs "$1" && mount -t tmpfs tmpfs "$2" || exit 99
                           shift 2; exec "$@"' sh "$build" "$source")
  echo "the source and build trees are hidden from the installed programs"
else
  echo "note: unshare is not allowed here; the trees stay, the reported paths are checked"
fi
# In the work folder, without any way to other data: no MPML3D_DATA_DIR, no display.
installed() {
  (cd "$work" && env -u MPML3D_DATA_DIR -u DISPLAY -u WAYLAND_DISPLAY -u QT_QPA_PLATFORM \
     "${hide[@]}" "$@")
}
if [ "${#hide[@]}" -gt 0 ]; then
  installed test ! -e "$source/examples" || fail "the source tree is still reachable"
fi

# What is installed where.
for f in bin/mpml3d bin/mpml3d-studio \
         share/mpml3d-studio/characters/mannequin share/mpml3d-studio/examples/museum-guide.mpml3d \
         share/mpml3d-studio/doc/language-reference.md share/mpml3d-studio/schema/mpml3d.xsd \
         share/man/man1/mpml3d.1 share/man/man1/mpml3d-studio.1 \
         share/bash-completion/completions/mpml3d share/applications/mpml3d-studio.desktop \
         share/icons/hicolor/scalable/apps/mpml3d-studio.svg share/mime/packages/mpml3d-studio.xml \
         share/doc/mpml3d-studio/LICENSE share/doc/mpml3d-studio/THIRD-PARTY.md; do
  [ -e "$prefix/$f" ] || fail "$f is not installed"
done
for m in mpml3d-gui.so mpml3d-import.so; do
  [ -n "$(find "$prefix" -name "$m")" ] || fail "the module $m is not installed"
done

# The data the installed tool finds: all of it inside the moved prefix.
paths=$(installed "$prefix/bin/mpml3d" paths) || fail "mpml3d paths failed"
echo "$paths"
grep -q "^data	$data	(installed)$" <<<"$paths" || fail "the data folder is not $data"
while IFS=$'\t' read -r kind path _; do
  case "$path" in "$data"/*|"$data") ;; *) fail "$kind is at $path, outside $data" ;; esac
done <<<"$paths"

version=$(installed "$prefix/bin/mpml3d" --version)
[[ $version == "mpml3d "* ]] || fail "mpml3d --version said '$version'"
installed "$prefix/bin/mpml3d-studio" --version | grep -q "MPML3D Studio" ||
  fail "mpml3d-studio --version"
installed "$prefix/bin/mpml3d-studio" --help | grep -q -- "--data-dir" || fail "mpml3d-studio --help"

# check: every installed example is clean (they use the installed mannequin).
installed "$prefix/bin/mpml3d" check "$data"/examples/*.mpml3d || fail "mpml3d check"

# run: a trace comes out.
installed "$prefix/bin/mpml3d" run "$data/examples/museum-guide.mpml3d" --until 3 \
  --trace "$work/trace.jsonl" || fail "mpml3d run"
grep -q '"gesture' "$work/trace.jsonl" || fail "the trace has no gestures: $(head -c 400 "$work/trace.jsonl")"

# render: frames of the installed character (the module from lib/mpml3d, a private Xvfb).
installed "$prefix/bin/mpml3d" render "$data/examples/yuki-and-ken.mpml3d" --at 0,1 \
  --size 160x120 --out "$work/frames" || fail "mpml3d render"
for t in 0.000 1.000; do
  [ -s "$work/frames/frame-$t.png" ] || fail "frame-$t.png was not written"
done

# The same with MPML3D_DATA_DIR pointing at a copy elsewhere: that copy is used.
cp -r "$data" "$work/other"
other=$(cd "$work" && env MPML3D_DATA_DIR="$work/other" "${hide[@]}" "$prefix/bin/mpml3d" paths)
grep -q "^characters	$work/other/characters$" <<<"$other" || fail "MPML3D_DATA_DIR: $other"
echo "PASS"
