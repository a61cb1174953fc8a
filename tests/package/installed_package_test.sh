#!/usr/bin/env bash
# Builds the .deb from a built tree, installs it with dpkg -i (as root: this
# changes the machine, so scripts/test runs it, not ctest), checks what the
# package set up, then runs the *installed* daemon by hand (systemd need not be
# PID 1) as the mwdd user against the installed mwd-sim over Modbus-RTU on a
# pty, and reads it with the installed mwdctl: as a member of the mwdd group
# (allowed) and as a user outside it (refused), as on a rig; and runs the
# installed mwd-web as the mwd-web user against that daemon's display socket,
# fetching the page and /healthz (python3's urllib) as a browser would; and
# the installed mwd-uplink as the mwd-uplink user against that socket, with
# no broker there (it must say so and keep going).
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
sim_pid=""; mwdd_pid=""; web_pid=""; uplink_pid=""
cleanup() {
  [ -n "$uplink_pid" ] && kill "$uplink_pid" 2>/dev/null && wait "$uplink_pid" 2>/dev/null
  [ -n "$web_pid" ] && kill "$web_pid" 2>/dev/null && wait "$web_pid" 2>/dev/null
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
dpkg-query -W -f='${Conffiles}\n' mwdd | grep -q '^ /etc/mwd-web/mwd-web.toml '
check "dpkg knows /etc/mwd-web/mwd-web.toml as a conffile" $?
dpkg-query -W -f='${Conffiles}\n' mwdd | grep -q '^ /etc/mwd-uplink/mwd-uplink.toml '
check "dpkg knows /etc/mwd-uplink/mwd-uplink.toml as a conffile" $?

# What postinst set up.
getent passwd mwdd >/dev/null; check "postinst created the user mwdd" $?
getent group mwdd >/dev/null; check "postinst created the group mwdd" $?
[ "$(getent passwd mwdd | cut -d: -f6)" = /var/lib/mwdd ]; check "mwdd's home is /var/lib/mwdd" $?
case "$(getent passwd mwdd | cut -d: -f7)" in */nologin|*/false) true ;; *) false ;; esac
check "mwdd cannot log in" $?
mwdd_gid=$(getent group mwdd | cut -d: -f3)
getent passwd mwd-web >/dev/null; check "postinst created the user mwd-web" $?
id -nG mwd-web 2>/dev/null | tr ' ' '\n' | grep -qx mwdd; check "mwd-web is in the group mwdd ($(id -nG mwd-web 2>/dev/null))" $?
case "$(getent passwd mwd-web | cut -d: -f7)" in */nologin|*/false) true ;; *) false ;; esac
check "mwd-web cannot log in" $?
getent passwd mwd-uplink >/dev/null; check "postinst created the user mwd-uplink" $?
id -nG mwd-uplink 2>/dev/null | tr ' ' '\n' | grep -qx mwdd; check "mwd-uplink is in the group mwdd ($(id -nG mwd-uplink 2>/dev/null))" $?
case "$(getent passwd mwd-uplink | cut -d: -f7)" in */nologin|*/false) true ;; *) false ;; esac
check "mwd-uplink cannot log in" $?
pwf=/etc/mwd-uplink/password
[ -f "$pwf" ] && [ "$(stat -c '%a %U %G' "$pwf")" = "600 root root" ]
check "postinst made $pwf for LoadCredential= ($(stat -c '%s bytes, %a %U:%G' "$pwf" 2>/dev/null); 0600 root:root)" $?
if command -v systemctl >/dev/null && [ -d /run/systemd/system ]; then
  e=$(systemctl is-enabled mwd-uplink.service 2>/dev/null); a=$(systemctl is-active mwd-uplink.service 2>/dev/null)
  [ "$e" != enabled ] && [ "$a" != active ]; check "mwd-uplink.service is neither enabled nor started ($e, $a)" $?
fi
tok=/etc/mwd-web/token
[ -f "$tok" ] && [ "$(stat -c '%a %U %G' "$tok")" = "600 root root" ] && grep -Eqx '[0-9a-f]{48}' "$tok"
check "postinst made $tok: 48 hex digits, $(stat -c '%a %U:%G' "$tok" 2>/dev/null) (0600 root:root)" $?

# The installed files.
/usr/sbin/mwdd --version | grep -q '^mwdd [0-9]'; check "/usr/sbin/mwdd --version" $?
/usr/sbin/mwdd --check-config --config /etc/mwdd/mwdd.toml >/dev/null
check "the installed /etc/mwdd/mwdd.toml passes --check-config" $?
/usr/bin/mwdctl --help >/dev/null 2>&1; check "/usr/bin/mwdctl runs" $?
/usr/bin/mwd-sim --help >/dev/null 2>&1; check "/usr/bin/mwd-sim runs" $?
/usr/bin/mwd-web --version | grep -q '^mwd-web [0-9]'; check "/usr/bin/mwd-web --version" $?
/usr/bin/mwd-web --check-config --config /etc/mwd-web/mwd-web.toml >/dev/null
check "the installed /etc/mwd-web/mwd-web.toml passes mwd-web --check-config" $?
/usr/bin/mwd-uplink --version | grep -q '^mwd-uplink [0-9]'; check "/usr/bin/mwd-uplink --version ($(/usr/bin/mwd-uplink --version))" $?
# As shipped, [site] rig and well are commented out: refused, with the reason.
msg=$(setpriv --reuid=mwd-uplink --regid=mwd-uplink --init-groups -- \
      /usr/bin/mwd-uplink --check-config --config /etc/mwd-uplink/mwd-uplink.toml 2>&1); rc=$?
[ $rc -eq 1 ] && grep -Eq 'site\.rig: is required|\[site\] rig:? is required' <<<"$msg"
check "mwd-uplink --check-config refuses the installed /etc/mwd-uplink/mwd-uplink.toml (exit $rc: $msg)" $?
if command -v systemd-analyze >/dev/null; then
  out=$(systemd-analyze verify --man=no /lib/systemd/system/mwdd.service /lib/systemd/system/mwdd-plc.socket \
        /lib/systemd/system/mwd-web.service /lib/systemd/system/mwd-uplink.service 2>&1)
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

# The installed mwd-web, run as the service would run it: user mwd-web (in the
# group mwdd, for the socket), umask 0077, the token as a systemd credential
# (a directory of its own with the file 0400 mwd-web, as LoadCredential= makes
# it) and commands on, so that the token postinst made is what mwd-web reads.
# Port 0: any free port (the log says which).
creds=$run/credentials
install -d -o mwd-web -g mwd-web -m 0500 "$creds"
install -o mwd-web -g mwd-web -m 0400 /etc/mwd-web/token "$creds/mwd-web-token"
sed -e 's|^socket = .*|socket = "'"$run"'/display.sock"|' -e 's|^port = 8080|port = 0|' \
    -e '/^\[commands\]/,/^\[/s|^enabled = false|enabled = true|' /etc/mwd-web/mwd-web.toml >"$run/mwd-web.toml"
chmod 0644 "$run/mwd-web.toml"
as_web=(env CREDENTIALS_DIRECTORY="$creds" setpriv --reuid=mwd-web --regid=mwd-web --init-groups --)
"${as_web[@]}" /usr/bin/mwd-web --check-config --config "$run/mwd-web.toml" >/dev/null
check "mwd-web --check-config with commands on reads the token postinst made (as a credential)" $?
(umask 0077; exec "${as_web[@]}" /usr/bin/mwd-web --config "$run/mwd-web.toml") >"$tmp/web.log" 2>&1 &
web_pid=$!
port=""
for _ in $(seq 100); do
  port=$(sed -n 's|.* serving http://127\.0\.0\.1:\([0-9]*\)/ .*|\1|p' "$tmp/web.log" | head -1)
  [ -n "$port" ] && break; kill -0 "$web_pid" 2>/dev/null || break; sleep 0.1
done
[ -n "$port" ] && grep -q 'commands on' "$tmp/web.log"
check "the installed mwd-web (user mwd-web) serves http://127.0.0.1:${port:-?}/, commands on" $?
web_get() {  # web_get PATH: the body, or nothing and exit 1
  python3 - "http://127.0.0.1:$port$1" <<'PY'
import sys, urllib.request
with urllib.request.urlopen(sys.argv[1], timeout=5) as r:
    if r.status != 200: sys.exit(1)
    sys.stdout.write(r.read().decode("utf-8"))
PY
}
health=1
for _ in $(seq 50); do
  [ -n "$port" ] || break
  web_get /healthz >"$tmp/healthz.json" 2>/dev/null &&
    python3 -c 'import json,sys; sys.exit(0 if json.load(open(sys.argv[1]))["upstream"]=="connected" else 1)' \
      "$tmp/healthz.json" && { health=0; break; }
  sleep 0.1
done
check "GET /healthz: upstream connected to the installed mwdd ($(cat "$tmp/healthz.json" 2>/dev/null))" $health
[ -n "$port" ] && web_get / >"$tmp/index.html" 2>/dev/null && grep -qi '<html' "$tmp/index.html" &&
  grep -q 'app.js' "$tmp/index.html"
check "GET /: the page ($(wc -c <"$tmp/index.html" 2>/dev/null) bytes of HTML, loading app.js)" $?
[ "$(awk '/^Uid:/ { print $2 }' "/proc/$web_pid/status" 2>/dev/null)" = "$(id -u mwd-web)" ]
check "it runs as the user mwd-web (uid $(id -u mwd-web))" $?

# The installed mwd-uplink, run as the service would run it: user
# mwd-uplink (in the group mwdd), umask 0077, a state directory 0750 of its
# own like StateDirectory=; the installed configuration with rig and well set,
# the test's display socket, and a broker on a loopback port where nothing
# listens.
install -d -o mwd-uplink -g mwd-uplink -m 0750 "$run/uplink-state"
broker_port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
sed -e 's/^#rig = .*/rig = "test-rig"/' -e 's/^#well = .*/well = "test-well"/' \
    -e "s/^#port = 1883 .*/port = $broker_port/" -e 's/^reconnect_max_s = .*/reconnect_max_s = 2.0/' \
    -e 's|^socket = .*|socket = "'"$run"'/display.sock"|' -e 's|^directory = .*|directory = "'"$run"'/uplink-state"|' \
    /etc/mwd-uplink/mwd-uplink.toml >"$run/mwd-uplink.toml"
chmod 0644 "$run/mwd-uplink.toml"
as_uplink=(setpriv --reuid=mwd-uplink --regid=mwd-uplink --init-groups --)
msg=$("${as_uplink[@]}" /usr/bin/mwd-uplink --check-config --config "$run/mwd-uplink.toml" 2>&1)
check "mwd-uplink --check-config accepts the installed configuration with rig and well set ($msg)" $?
(umask 0077; exec "${as_uplink[@]}" /usr/bin/mwd-uplink --config "$run/mwd-uplink.toml") >"$tmp/uplink.log" 2>&1 &
uplink_pid=$!
in_uplink_log() { grep -q -- "$1" "$tmp/uplink.log"; }
wait_for_log() { for _ in $(seq 100); do in_uplink_log "$1" && return 0; kill -0 "$uplink_pid" 2>/dev/null || return 1; sleep 0.1; done; return 1; }
wait_for_log "connected to mwdd's display socket"
check "the installed mwd-uplink (user mwd-uplink) connects to mwdd's display socket" $?
wait_for_log "cannot connect to the MQTT broker 127.0.0.1:$broker_port: .*; next attempt in"
check "... and says the broker is not there ($(grep -m1 -o 'cannot connect to the MQTT broker.*' "$tmp/uplink.log"))" $?
for _ in $(seq 50); do [ -s "$run/uplink-state/cursor.json" ] && break; sleep 0.1; done
[ "$(stat -c '%a %U' "$run/uplink-state/cursor.json" 2>/dev/null)" = "600 mwd-uplink" ]
check "it keeps its cursor in its state directory, 0600 mwd-uplink ($(stat -c '%a %U' "$run/uplink-state/cursor.json" 2>/dev/null))" $?
[ "$(awk '/^Uid:/ { print $2 }' "/proc/$uplink_pid/status" 2>/dev/null)" = "$(id -u mwd-uplink)" ]
check "it runs as the user mwd-uplink (uid $(id -u mwd-uplink))" $?
kill -TERM "$uplink_pid"; wait "$uplink_pid"; rc=$?; uplink_pid=""
[ $rc -eq 0 ] && in_uplink_log 'stopping: saving the cursor'
check "SIGTERM stops mwd-uplink cleanly (exit $rc)" $?

kill -TERM "$mwdd_pid"; wait "$mwdd_pid"; rc=$?; mwdd_pid=""
check "SIGTERM stops it cleanly (exit $rc)" $rc
if [ -n "$web_pid" ]; then
  gone=1
  for _ in $(seq 50); do
    web_get /healthz 2>/dev/null | python3 -c 'import json,sys; sys.exit(0 if json.load(sys.stdin)["upstream"]=="connecting" else 1)' \
      2>/dev/null && { gone=0; break; }
    sleep 0.1
  done
  check "mwd-web notices mwdd gone (/healthz: upstream connecting) and keeps serving" $gone
  kill -TERM "$web_pid"; wait "$web_pid"; rc=$?; web_pid=""
  check "SIGTERM stops mwd-web cleanly (exit $rc)" $rc
fi
[ ! -e "$run/display.sock" ]; check "the socket is removed on exit" $?
[ -s "$run/state/fit.json" ] && [ "$(stat -c %U "$run/state/fit.json")" = mwdd ]
check "the fit is saved in the state directory, owned by mwdd" $?
[ $fail -eq 0 ] || { echo "--- mwdd log"; cat "$tmp/mwdd.log"; echo "--- mwd-sim log"; cat "$tmp/sim.log"
                     [ -f "$tmp/web.log" ] && { echo "--- mwd-web log"; cat "$tmp/web.log"; }
                     [ -f "$tmp/uplink.log" ] && { echo "--- mwd-uplink log"; cat "$tmp/uplink.log"; }; }

[ $fail -eq 0 ] && echo "installed package: all checks passed"
exit $fail
