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

# mwd_build PRESET: configure (once) and build.
mwd_build() {
  local preset=$1
  echo "==> building ($preset)"
  cmake --preset "$preset" -S "$MWD_ROOT" >/dev/null
  cmake --build --preset "$preset" --parallel "$(nproc)"
}
