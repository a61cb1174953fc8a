#!/usr/bin/env bash
# Debian's own checker on the built .deb (from build_package.sh): lintian at its
# default level must report no error (E:) and no warning (W:). Overrides live in
# the package (/usr/share/lintian/overrides/mwdd, from cmake/debian/lintian-overrides),
# each with its reason; the overridden tags are printed (O:) but do not fail.
#     lintian_check.sh OUT_DIR
set -u
out=${1:?usage: $0 OUT_DIR}
deb=$(readlink -f "$out/mwdd.deb")
[ -f "$deb" ] || { echo "FAIL no package at $out/mwdd.deb (package.build)"; exit 1; }
command -v lintian >/dev/null || { echo "FAIL lintian is not installed (Debian package lintian)"; exit 1; }

start=$(date +%s%N)
# --default-display-level: E and W whatever a lintianrc on this machine says,
# plus I (information: shown, never a failure, except an unused override) and
# the overridden tags (O:); no tag limit, so every instance is listed.
# --fail-on none: the tags are judged below (with --show-overrides, lintian's
# own --fail-on would count the overridden ones too), so a non-zero exit is
# lintian failing to run.
report=$(lintian --default-display-level --display-info --show-overrides --tag-display-limit 0 \
                 --fail-on none "$deb" 2>"$out/lintian.err")
rc=$?
ms=$(( ($(date +%s%N) - start) / 1000000 ))
secs=$(printf '%d.%03d' $((ms / 1000)) $((ms % 1000)))
printf '%s\n' "$report" >"$out/lintian.txt"
echo "     lintian $(lintian --print-version) on $(basename "$deb"): exit $rc, ${secs} s"
[ -n "$report" ] && printf '%s\n' "$report" | sed 's/^/     /'
# lintian warns on stderr when run as root; anything else there is shown.
grep -v 'running with root privileges is not recommended' "$out/lintian.err" | sed 's/^/     stderr: /'

fail=0
bad=$(printf '%s\n' "$report" | grep -E '^[EW]: ' || true)
if [ -n "$bad" ]; then
  echo "FAIL lintian reports $(printf '%s\n' "$bad" | wc -l) error(s)/warning(s):"
  printf '%s\n' "$bad" | sed 's/^/       /'
  fail=1
else
  echo "ok   lintian: no error, no warning"
fi
if [ $rc -ne 0 ]; then
  echo "FAIL lintian exited $rc (it did not run to the end)"
  fail=1
fi
# An override that no longer matches any tag is stale and must go (lintian
# says so only at the info level).
stale=$(printf '%s\n' "$report" | grep -E '^I: .* (unused|mismatched)-override' || true)
if [ -n "$stale" ]; then
  echo "FAIL stale lintian override(s) in cmake/debian/lintian-overrides:"
  printf '%s\n' "$stale" | sed 's/^/       /'
  fail=1
fi
# The overrides themselves: each has its reason in a comment right above it,
# and none hides an error (the errors this package had, no-copyright-file,
# no-changelog and bogus-mail-host, above all).
overrides=$out/root/usr/share/lintian/overrides/mwdd
if [ -f "$overrides" ]; then
  prev=""
  while IFS= read -r line; do
    case "$line" in
      '#'*|'') ;;
      *)
        tag=$(sed -E 's/^[^:]+: *//; s/[[:space:]].*//' <<<"$line")
        severity=$(sed -n 's/^Severity: //p' /usr/share/lintian/tags/*/"$tag".tag 2>/dev/null | head -1)
        [ "$severity" != error ] || { echo "FAIL override of an error ($tag): $line"; fail=1; }
        [[ "$prev" == '#'* ]] || { echo "FAIL override without its reason in a comment above it: $line"; fail=1; }
        ;;
    esac
    prev=$line
  done <"$overrides"
fi
if printf '%s\n' "$report" | grep -q '^O: '; then
  echo "     overridden (reasons in /usr/share/lintian/overrides/mwdd):"
  printf '%s\n' "$report" | grep '^O: ' | sed 's/^/       /'
fi
[ $fail -eq 0 ] && echo "package lintian: all checks passed"
exit $fail
