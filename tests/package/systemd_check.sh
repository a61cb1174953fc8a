#!/usr/bin/env bash
# systemd's own checks of the units as the package installs them (OUT/root from
# build_package.sh):
#     systemd_check.sh verify OUT_DIR
#         systemd-analyze verify, with the unpacked package as the root (so the
#         ExecStart= binaries it checks are the packaged ones): no output at all.
#     systemd_check.sh security OUT_DIR MAX [WEB_MAX [UPLINK_MAX]]
#         systemd-analyze security --offline=true: mwdd.service's overall
#         exposure <= MAX, mwd-web.service's <= WEB_MAX (default 2.0),
#         mwd-uplink.service's <= UPLINK_MAX (default 2.0); every score is
#         printed.
set -u
mode=$1; out=$2; root=$out/root
units=(lib/systemd/system/mwdd.service lib/systemd/system/mwdd-plc.socket lib/systemd/system/mwd-web.service
       lib/systemd/system/mwd-uplink.service)
command -v systemd-analyze >/dev/null || { echo "FAIL systemd-analyze not installed (package systemd)"; exit 1; }

case $mode in
verify)
  # A copy of the unpacked package (the other tests keep theirs as unpacked)
  # with what the package relies on from the system: the host's own units
  # (sysinit.target, network.target, ...) and /bin/sh, which ExecReload=
  # runs. verify then loads the units from this root and checks every Exec
  # line against a file in it: a binary installed elsewhere is an error.
  vroot=$out/verify-root
  rm -rf "$vroot"; cp -a "$root" "$vroot"
  mkdir -p "$vroot/bin"; cp -L /bin/sh "$vroot/bin/sh"
  cp -an /lib/systemd/system/. "$vroot/lib/systemd/system/"
  root=$vroot
  log=$out/verify.log
  (cd "$root" && SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no --root="$root" "${units[@]/#/$root/}") \
      >"$log" 2>&1
  rc=$?
  cat "$log"
  if [ $rc -ne 0 ] || [ -s "$log" ]; then echo "FAIL systemd-analyze verify (exit $rc, output above)"; exit 1; fi
  echo "ok   systemd-analyze verify: clean on ${units[*]}"
  ;;
security)
  max=$3; web_max=${4:-2.0}; uplink_max=${5:-2.0}
  fail=0
  for pair in "mwdd.service $max" "mwd-web.service $web_max" "mwd-uplink.service $uplink_max"; do
    read -r name limit <<<"$pair"
    log=$out/security-$name.log
    systemd-analyze security --offline=true --root="$root" "$root/lib/systemd/system/$name" >"$log" 2>&1
    rc=$?
    echo "---- $name (what is not ✓)"
    grep -v '✓' "$log"
    score=$(sed -n "s/.*Overall exposure level for ${name//./\\.}: \([0-9][0-9]*\.[0-9]\).*/\1/p" "$log")
    if [ -z "$score" ]; then
      echo "FAIL no overall exposure level for $name in the output (exit $rc)"; fail=1; continue
    fi
    if awk -v s="$score" -v m="$limit" 'BEGIN { exit !(s <= m) }'; then
      echo "ok   systemd-analyze security: $name exposure $score <= $limit"
    else
      echo "FAIL systemd-analyze security: $name exposure $score > $limit"; fail=1
    fi
  done
  exit $fail
  ;;
*) echo "usage: $0 verify|security OUT_DIR [MAX [WEB_MAX [UPLINK_MAX]]]"; exit 2 ;;
esac
