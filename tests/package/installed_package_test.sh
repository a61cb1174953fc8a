#!/usr/bin/env bash
# Builds the .deb from a built tree, installs it with dpkg -i (as root: this
# changes the machine, so scripts/test runs it, not ctest), checks what the
# package set up, then runs the *installed* daemon by hand (systemd need not be
# PID 1) as the mwdd user against the installed mwd-sim over Modbus-RTU on a
# pty, and reads it with the installed mwdctl: as a member of the mwdd group
# (allowed) and as a user outside it (refused), as on a rig.
#     tests/package/installed_package_test.sh BUILD_DIR
# Re-runnable: dpkg -i over an existing install is a reinstall; nothing is
# purged afterwards.
set -u
here=$(cd "$(dirname "$0")" && pwd)
build=$(cd "${1:?usage: $0 BUILD_DIR}" && pwd)
if [ "$(id -u)" -ne 0 ]; then
  command -v sudo >/dev/null && exec sudo "$0" "$build"
  echo "FAIL installed_package_test.sh needs root (dpkg -i)"; exit 1
fi

fail=0
check() { if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
tmp=$(mktemp -d /tmp/mwdd-installed.XXXXXX)
chmod 0755 "$tmp"
sim_pid=""; mwdd_pid=""
cleanup() {
  [ -n "$mwdd_pid" ] && kill "$mwdd_pid" 2>/dev/null && wait "$mwdd_pid" 2>/dev/null
  [ -n "$sim_pid" ] && kill "$sim_pid" 2>/dev/null && wait "$sim_pid" 2>/dev/null
  rm -rf "$tmp"
}
trap cleanup EXIT

echo "==> building the package ($build)"
bash "$here/build_package.sh" "$build" "$tmp/pkg" | head -1 || exit 1
[ -f "$tmp/pkg/mwdd.deb" ] || { echo "FAIL no package built"; exit 1; }

echo "==> dpkg -i $(basename "$(readlink "$tmp/pkg/mwdd.deb")")"
DEBIAN_FRONTEND=noninteractive dpkg -i "$tmp/pkg/mwdd.deb" >"$tmp/dpkg.log" 2>&1
rc=$?; [ $rc -eq 0 ] || cat "$tmp/dpkg.log"
check "dpkg -i installs the package" $rc
[ "$(dpkg-query -W -f='${Status}' mwdd 2>/dev/null)" = "install ok installed" ]
check "dpkg reports mwdd installed" $?
dpkg-query -W -f='${Conffiles}\n' mwdd | grep -q '^ /etc/mwdd/mwdd.toml '
check "dpkg knows /etc/mwdd/mwdd.toml as a conffile" $?

# What postinst set up.
getent passwd mwdd >/dev/null; check "postinst created the user mwdd" $?
getent group mwdd >/dev/null; check "postinst created the group mwdd" $?
[ "$(getent passwd mwdd | cut -d: -f6)" = /var/lib/mwdd ]; check "mwdd's home is /var/lib/mwdd" $?
case "$(getent passwd mwdd | cut -d: -f7)" in */nologin|*/false) true ;; *) false ;; esac
check "mwdd cannot log in" $?
mwdd_gid=$(getent group mwdd | cut -d: -f3)

# The installed files.
/usr/sbin/mwdd --version | grep -q '^mwdd [0-9]'; check "/usr/sbin/mwdd --version" $?
/usr/sbin/mwdd --check-config --config /etc/mwdd/mwdd.toml >/dev/null
check "the installed /etc/mwdd/mwdd.toml passes --check-config" $?
/usr/bin/mwdctl --help >/dev/null 2>&1; check "/usr/bin/mwdctl runs" $?
/usr/bin/mwd-sim --help >/dev/null 2>&1; check "/usr/bin/mwd-sim runs" $?
if command -v systemd-analyze >/dev/null; then
  out=$(systemd-analyze verify --man=no /lib/systemd/system/mwdd.service /lib/systemd/system/mwdd-plc.socket 2>&1)
  rc=$?; [ -n "$out" ] && echo "$out"
  [ $rc -eq 0 ] && [ -z "$out" ]; check "systemd-analyze verify is clean on the installed units" $?
fi

# The installed daemon, run by hand as the service would run it: user mwdd,
# umask 0077, a runtime directory 0750 mwdd:mwdd like RuntimeDirectory=.
run=$tmp/run
install -d -o mwdd -g mwdd -m 0750 "$run" "$run/state"
as_mwdd=(setpriv --reuid=mwdd --regid=mwdd --init-groups --)
cat >"$run/mwdd.toml" <<EOF
[link]
kind = "rtu"
[rtu]
device = "$run/tool.pty"
baud = 115200
parity = "E"
poll_rate_hz = 50
[reference]
mode = "sweep-mean"
[display]
socket = "$run/display.sock"
mode = "0660"
group = "mwdd"
[state]
directory = "$run/state"
min_interval_s = 0
max_interval_s = 0
EOF
# The PLC server, once the daemon has one, on any free port (its default, 1502,
# may be taken on a shared test machine); left out while [plc] is unknown.
cp "$run/mwdd.toml" "$run/plc.toml" && printf '[plc]\nport = 0\n' >>"$run/plc.toml"
/usr/sbin/mwdd --check-config --config "$run/plc.toml" >/dev/null 2>&1 && mv "$run/plc.toml" "$run/mwdd.toml"
rm -f "$run/plc.toml"
chmod 0644 "$run/mwdd.toml"
(umask 0077; exec "${as_mwdd[@]}" /usr/bin/mwd-sim rtu --pty "$run/tool.pty" --baud 115200) >"$tmp/sim.log" 2>&1 &
sim_pid=$!
for _ in $(seq 100); do [ -e "$run/tool.pty" ] && break; sleep 0.1; done
[ -e "$run/tool.pty" ]; check "the installed mwd-sim opened its pty" $?
(umask 0077; exec "${as_mwdd[@]}" /usr/sbin/mwdd --config "$run/mwdd.toml") >"$tmp/mwdd.log" 2>&1 &
mwdd_pid=$!
for _ in $(seq 100); do [ -S "$run/display.sock" ] && break; kill -0 "$mwdd_pid" 2>/dev/null || break; sleep 0.1; done
[ -S "$run/display.sock" ]; check "the installed mwdd (user mwdd) opened its display socket" $?
[ "$(stat -c '%a %U %G' "$run/display.sock" 2>/dev/null)" = "660 mwdd mwdd" ]
check "the socket is 0660 mwdd:mwdd ($(stat -c '%a %U %G' "$run/display.sock" 2>/dev/null))" $?

# An operator in the group mwdd reads the status; someone outside it cannot.
operator=(setpriv --reuid=nobody --regid=nogroup --groups="$mwdd_gid" --)
outsider=(setpriv --reuid=nobody --regid=nogroup --clear-groups --)
link_up=1
for _ in $(seq 50); do
  "${operator[@]}" /usr/bin/mwdctl status --socket "$run/display.sock" --json >"$tmp/status.json" 2>"$tmp/status.err" &&
    python3 -c 'import json,sys; s=json.load(open(sys.argv[1])); sys.exit(0 if s["link"]["state"]=="up" and s["frames"]>0 else 1)' \
      "$tmp/status.json" && { link_up=0; break; }
  sleep 0.2
done
check "a member of the group mwdd reads status: link up, frames counted" $link_up
"${operator[@]}" /usr/bin/mwdctl status --socket "$run/display.sock" | sed 's/^/     /'
"${outsider[@]}" /usr/bin/mwdctl status --socket "$run/display.sock" >/dev/null 2>"$tmp/outsider.err"
[ $? -ne 0 ] && grep -qi 'permission denied' "$tmp/outsider.err"
check "a user outside the group mwdd is refused ($(head -1 "$tmp/outsider.err"))" $?

# One full rotation of the simulated tool (6 s at 10 rpm) gives a fit, saved
# in the state directory.
fit=1
for _ in $(seq 150); do
  "${operator[@]}" /usr/bin/mwdctl status --socket "$run/display.sock" --json >"$tmp/status.json" 2>/dev/null &&
    python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["has_fit"] else 1)' "$tmp/status.json" &&
    { fit=0; break; }
  sleep 0.1
done
check "the installed daemon refits after a full rotation" $fit

kill -TERM "$mwdd_pid"; wait "$mwdd_pid"; rc=$?; mwdd_pid=""
check "SIGTERM stops it cleanly (exit $rc)" $rc
[ ! -e "$run/display.sock" ]; check "the socket is removed on exit" $?
[ -s "$run/state/fit.json" ] && [ "$(stat -c %U "$run/state/fit.json")" = mwdd ]
check "the fit is saved in the state directory, owned by mwdd" $?
[ $fail -eq 0 ] || { echo "--- mwdd log"; cat "$tmp/mwdd.log"; echo "--- mwd-sim log"; cat "$tmp/sim.log"; }

[ $fail -eq 0 ] && echo "installed package: all checks passed"
exit $fail
