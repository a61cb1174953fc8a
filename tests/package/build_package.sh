#!/usr/bin/env bash
# Builds the .deb from a configured and built tree with cpack, then unpacks it
# for the other package tests: OUT/root (dpkg-deb -x), OUT/control (dpkg-deb -e),
# OUT/mwdd.deb (a link to the package).
#     build_package.sh BUILD_DIR OUT_DIR
set -euo pipefail
build=$1; out=$2
rm -rf "$out"; mkdir -p "$out"
cpack -G DEB --config "$build/CPackConfig.cmake" -B "$out/cpack" >"$out/cpack.log" 2>&1 || {
  cat "$out/cpack.log" >&2; echo "FAIL cpack -G DEB" >&2; exit 1; }
debs=("$out"/cpack/*.deb)
[ ${#debs[@]} -eq 1 ] && [ -f "${debs[0]}" ] || { echo "FAIL expected one .deb, got: ${debs[*]}" >&2; exit 1; }
ln -s "${debs[0]}" "$out/mwdd.deb"
dpkg-deb -x "$out/mwdd.deb" "$out/root"
dpkg-deb -e "$out/mwdd.deb" "$out/control"
echo "ok   built $(basename "${debs[0]}") ($(du -k "${debs[0]}" | cut -f1) KiB)"
dpkg-deb -I "$out/mwdd.deb"
