# Shared by scripts/test and scripts/demo: install missing Debian packages, build.
# Sourced, not run.

MWD_ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)

# Debian packages the build and the tests need (one per line in scripts/debian-packages.txt).
mwd_install_packages() {
  local missing=() pkg
  while read -r pkg; do
    pkg=${pkg%%#*}; pkg=${pkg//[[:space:]]/}
    [ -n "$pkg" ] || continue
    dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed" || missing+=("$pkg")
  done <"$MWD_ROOT/scripts/debian-packages.txt"
  [ ${#missing[@]} -eq 0 ] && return 0
  echo "==> installing missing Debian packages: ${missing[*]}"
  local sudo=()
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "error: run as root (or install sudo) to install: ${missing[*]}" >&2; return 1; }
    sudo=(sudo)
  fi
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq
  "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# mwd_check_package_list SCOPE: prove scripts/debian-packages.txt complete for
# what SCOPE (test or demo) runs, in a clean tree that has only that list
# (scripts/package_check). MWD_SKIP_PACKAGE_CHECK=1 skips it, loudly: for a
# machine that cannot reach Debian's archive.
mwd_check_package_list() {
  if [ "${MWD_SKIP_PACKAGE_CHECK:-0}" = 1 ]; then
    echo "==> package list check: SKIPPED (MWD_SKIP_PACKAGE_CHECK=1); the list is not proven complete" >&2
    return 0
  fi
  bash "$MWD_ROOT/scripts/package_check/check_package_list.sh" --scope "$1"
}

# mwd_build PRESET: configure (once) and build.
mwd_build() {
  local preset=$1
  echo "==> building ($preset)"
  cmake --preset "$preset" -S "$MWD_ROOT" >/dev/null
  cmake --build --preset "$preset" --parallel "$(nproc)"
}
