#!/usr/bin/env bash
# deb.sh BUILD VERSION: builds the Debian package of BUILD with cpack into a temporary
# folder and checks its control fields, its files, the desktop entry (desktop-file-validate)
# and the MIME type, and that apt would install it here (apt-get -s).
set -euo pipefail
build=$(realpath "$1") version=$2
fail() { echo "FAIL: $*" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/mpml3d-deb.XXXXXX")
trap 'rm -rf "$work"' EXIT

(cd "$build" && cpack -G DEB -B "$work" >"$work/cpack.log") || { cat "$work/cpack.log"; fail "cpack"; }
deb=$(ls "$work"/mpml3d-studio_*.deb)
field() { dpkg-deb -f "$deb" "$1"; }
[ "$(field Package)" = mpml3d-studio ] || fail "Package: $(field Package)"
[ "$(field Version)" = "$version" ] || fail "Version: $(field Version), not $version"
[ "$(field Architecture)" = "$(dpkg --print-architecture)" ] || fail "Architecture: $(field Architecture)"
[ -n "$(field Maintainer)" ] && [ -n "$(field Description)" ] || fail "no Maintainer or Description"
depends=$(field Depends)
echo "Depends: $depends"
# The libraries found by dpkg-shlibdeps (with versions) and the programs and plugins listed.
for p in libqt6core6 libqt6gui6 libqt6widgets6 libqt6opengl6 libqscintilla2-qt6-15 \
         libespeak-ng1 libassimp5 libc6 libstdc++6; do
  [[ ", $depends" == *", $p (>= "* ]] || fail "Depends lacks a versioned $p"
done
for p in qt6-qpa-plugins libgl1-mesa-dri espeak-ng-data graphviz; do
  [[ ", $depends," == *", $p,"* ]] || fail "Depends lacks $p"
done

dpkg-deb -x "$deb" "$work/root"
for f in usr/bin/mpml3d usr/bin/mpml3d-studio usr/lib/mpml3d/mpml3d-gui.so \
         usr/share/mpml3d-studio/characters/mannequin usr/share/mpml3d-studio/examples \
         usr/share/mpml3d-studio/doc/language-reference.md usr/share/man/man1/mpml3d.1 \
         usr/share/bash-completion/completions/mpml3d \
         usr/share/icons/hicolor/scalable/apps/mpml3d-studio.svg \
         usr/share/doc/mpml3d-studio/LICENSE; do
  [ -e "$work/root/$f" ] || fail "the package lacks /$f"
done
desktop=$work/root/usr/share/applications/mpml3d-studio.desktop
desktop-file-validate "$desktop" || fail "desktop-file-validate"
grep -q '^MimeType=application/x-mpml3d;$' "$desktop" || fail "the desktop entry has no MIME type"
grep -q '^Exec=mpml3d-studio %F$' "$desktop" || fail "the desktop entry does not pass files"
mime=$work/root/usr/share/mime/packages/mpml3d-studio.xml
xmllint --noout "$mime" || fail "the MIME type's XML"
grep -q '<mime-type type="application/x-mpml3d">' "$mime" && grep -q 'pattern="\*.mpml3d"' "$mime" ||
  fail "the MIME type does not match *.mpml3d"
# The packaged tool runs from its place under /usr with its packaged data.
"$work/root/usr/bin/mpml3d" paths | grep -q "^data	$work/root/usr/share/mpml3d-studio	(installed)$" ||
  fail "the packaged tool does not find its data"
if command -v apt-get >/dev/null; then
  apt-get install -s "$deb" >"$work/apt.log" 2>&1 || { cat "$work/apt.log"; fail "apt-get install -s"; }
fi
echo PASS
