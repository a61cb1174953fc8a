#!/usr/bin/env bash
# Proves scripts/debian-packages.txt complete: installs that list, and nothing
# else, with no Recommends, into a clean Debian tree (mmdebstrap), then looks
# there for every Python import and every program that the project's scripts
# use (requirements.py lists them), and configures the build there (the
# libraries, compilers and tools CMake finds). A miss stops with the module or
# program named, where it is used, and which package provides it on this machine.
#
#   check_package_list.sh [--scope test|demo]...
#
# The tree is cached under $MWD_PACKAGE_TREE_CACHE (default
# /var/cache/mwdd-package-check), keyed by the hash of the list, the base
# variant and the apt sources; a changed list builds a new tree (a few
# minutes) and removes the old one. Needs root (mmdebstrap, chroot) and
# Debian's package archive.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)
list=$root/scripts/debian-packages.txt
# The base that a fresh Debian 12 machine is assumed to have: the packages of
# priority "required" (debootstrap's minbase; the debian:bookworm image).
variant=minbase
suite=bookworm
cache=${MWD_PACKAGE_TREE_CACHE:-/var/cache/mwdd-package-check}

scopes=()
while [ $# -gt 0 ]; do
  case $1 in
    --scope) scopes+=(--scope "${2:?--scope needs test or demo}"); shift 2 ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    *) echo "check_package_list: unknown option $1" >&2; exit 2 ;;
  esac
done

fail() { echo "check_package_list: $*" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || fail "needs root (mmdebstrap and chroot); run scripts/test as root"
command -v mmdebstrap >/dev/null || fail "mmdebstrap not found: it belongs in scripts/debian-packages.txt"

packages=$(sed 's/#.*//' "$list" | tr -s ' \t\n' '\n' | sed '/^$/d' | sort -u)
[ -n "$packages" ] || fail "$list lists no packages"
# apt's sources as this machine has them, so the tree gets the same versions.
sources=()
for f in /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources; do
  [ -s "$f" ] && grep -qv '^\s*\(#\|$\)' "$f" && sources+=("$f")
done
[ ${#sources[@]} -gt 0 ] || fail "no apt sources on this machine (/etc/apt/sources.list*)"
recipe_version=1
key=$( { echo "recipe $recipe_version $variant $suite"; echo "$packages"; cat "${sources[@]}"; } | sha256sum | cut -c1-16)
tree=$cache/$key

if [ ! -e "$tree/.complete" ]; then
  echo "==> package list check: building a clean $suite tree ($variant + the $(echo "$packages" | wc -l) listed packages, no Recommends) in $tree"
  mkdir -p "$cache"
  rm -rf "$tree" "$tree.partial"
  start=$SECONDS
  # Downloaded .debs are kept beside the trees (sync-in/sync-out), so that a
  # changed list downloads only what is new.
  mkdir -p "$cache/archives"
  if ! mmdebstrap --quiet --mode=root --variant="$variant" \
      --aptopt='APT::Install-Recommends "false"' \
      --skip=essential/unlink \
      --setup-hook='mkdir -p "$1"/var/cache/apt/archives/' \
      --setup-hook="sync-in $cache/archives /var/cache/apt/archives/" \
      --customize-hook="sync-out /var/cache/apt/archives $cache/archives" \
      --dpkgopt='path-exclude=/usr/share/doc/*' --dpkgopt='path-exclude=/usr/share/man/*' \
      --dpkgopt='path-exclude=/usr/share/locale/*' \
      --include="$(echo "$packages" | paste -sd, -)" \
      "$suite" "$tree.partial" "${sources[@]}" >"$cache/$key.log" 2>&1; then
    tail -n 30 "$cache/$key.log" >&2
    rm -rf "$tree.partial"
    fail "mmdebstrap could not install the list (log: $cache/$key.log): a package name may be wrong, or Debian's archive is out of reach"
  fi
  mv "$tree.partial" "$tree"
  touch "$tree/.complete"
  echo "    tree built in $((SECONDS - start)) s"
  # Older trees are of lists that are no longer ours.
  for old in "$cache"/*/; do
    case ${old%/} in "$tree"|"$cache/archives") continue ;; esac
    rm -rf "${old%/}" "${old%/}.log"
  done
else
  echo "==> package list check: cached tree $tree"
fi

reqs=$(/usr/bin/python3 "$here/requirements.py" "${scopes[@]}") || fail "requirements.py could not read the project's scripts (above)"
work=$tree/tmp/package-check
rm -rf "$work" && mkdir -p "$work"
printf '%s\n' "$reqs" >"$work/requirements.tsv"
cp "$here/probe_tree.py" "$work/"
echo "    $(grep -c '^python' "$work/requirements.tsv") Python imports, $(grep -c '^program' "$work/requirements.tsv") programs, $(grep -c '^path' "$work/requirements.tsv") paths"
set +e
chroot "$tree" /usr/bin/python3 /tmp/package-check/probe_tree.py /tmp/package-check/requirements.tsv >"$work/misses.tsv"
rc=$?
set -e
[ $rc -le 1 ] || fail "the probe could not run inside the tree (exit $rc): is python3 in the list?"
if [ $rc -eq 0 ]; then
  echo "    complete: every import and program was found in the tree"
  # The libraries and tools the build finds (find_package, pkg-config, the
  # compilers and Ninja): CMake's configure step in the tree, for each preset
  # that scripts/test builds. Configure only; the build itself runs on the host.
  mkdir -p "$work/src"
  tar -C "$root" --exclude=./build --exclude=./.git -cf - . | tar -C "$work/src" -xf -
  for preset in release asan fuzz; do
    if ! chroot "$tree" /usr/bin/cmake --preset "$preset" -S /tmp/package-check/src >"$work/configure-$preset.log" 2>&1; then
      echo "check_package_list: scripts/debian-packages.txt is incomplete: CMake's configure ($preset preset) fails with only its packages installed:" >&2
      grep -E -A3 'CMake Error|Could NOT find|not found' "$work/configure-$preset.log" | head -n 20 >&2
      rm -rf "$work"
      exit 1
    fi
  done
  echo "    the build configures there (release, asan, fuzz presets)"
  rm -rf "$work"
  exit 0
fi

echo "check_package_list: scripts/debian-packages.txt is incomplete; with only its packages installed (no Recommends):" >&2
while IFS=$'\t' read -r kind what where detail; do
  hint=$(/usr/bin/python3 "$here/host_provider.py" "$kind" "$what" "$detail" 2>/dev/null || true)
  echo "  - $kind $what ($where): $detail${hint:+; on this machine it comes from $hint}" >&2
done <"$work/misses.tsv"
rm -rf "$work"
exit 1
