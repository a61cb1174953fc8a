#!/bin/bash
# Runs inside the systemd guest (systemd_guest.sh boots it; mwdd-guest-test.service
# starts this as root once multi-user.target is reached). Installs the .deb the
# host put in SHARE and proves the units' settings by their effect on the
# running services (mwdd.service and mwdd-plc.socket, then mwd-web.service
# and mwd-uplink.service against that mwdd, and an upgrade that restarts them). Writes one line per check to SHARE/results.txt ("ok ...",
# "FAIL ...", "not applied here: ..."), the journal to SHARE/journal.txt, and
# the exit status to SHARE/guest_rc; the guest then powers off.
#     guest_test.sh SHARE
set -u
share=${1:?usage: guest_test.sh SHARE}
results=$share/results.txt
probe="python3 $share/probe.py"
: >"$results"
fail=0
t0=$SECONDS
# A trace of every command, for when something hangs (the host shows its tail).
exec 7>"$share/trace.log"; BASH_XTRACEFD=7; PS4='+ [$SECONDS] '; set -x
# Never hang the guest: after this many seconds the journal is saved and the
# test fails (the host's own timeout is the last resort).
( sleep "${MWD_GUEST_DEADLINE:-420}"
  echo "FAIL the guest checks did not finish within ${MWD_GUEST_DEADLINE:-420} s" >>"$results"
  journalctl -b --no-pager -o short-monotonic >"$share/journal.txt" 2>&1
  echo 1 >"$share/guest_rc"; systemctl poweroff --force --force ) &
say() { printf '%s\n' "$*" >>"$results"; printf '%s\n' "$*"; }
ok() { say "ok   $*"; }
bad() { say "FAIL $*"; fail=1; }
check() { if [ "$2" -eq 0 ]; then ok "$1"; else bad "$1"; fi; }
step() { say "---- [$((SECONDS - t0)) s] $*"; }
finish() {
  journalctl -b --no-pager -o short-monotonic >"$share/journal.txt" 2>&1
  say "guest: $((SECONDS - t0)) s of checks"
  echo "$fail" >"$share/guest_rc"
  exit "$fail"
}
# Waits up to $1 seconds for the command to succeed.
wait_for() { local end=$((SECONDS + $1)); shift; while ! "$@"; do [ $SECONDS -lt $end ] || return 1; sleep 0.2; done; }
# A client service of mwdd's display socket (mwd-web, mwd-uplink), from its
# /proc/PID/status: in the group mwdd, and sandboxed with no capabilities.
check_client_sandbox() {
  awk -v g="$mwdd_gid" '/^Groups:/ { for (i = 2; i <= NF; i++) if ($i == g) f = 1 } END { exit !f }' "$1"
  check "its supplementary groups include mwdd ($mwdd_gid), for the display socket" $?
  grep -q '^Seccomp:[[:space:]]*2$' "$1" && grep -q '^NoNewPrivs:[[:space:]]*1$' "$1" &&
    grep -q '^CapEff:[[:space:]]*0*$' "$1" && grep -q '^CapBnd:[[:space:]]*0*$' "$1"
  check "a seccomp filter, NoNewPrivs, no capabilities" $?
}
prop() { systemctl show -P "$2" "$1"; }
main_pid() { prop mwdd.service MainPID; }
status_json() { mwdctl status --socket /run/mwdd/display.sock --json 2>/dev/null; }
# status_is 'PYTHON EXPRESSION over s': true when the daemon's status satisfies it.
status_is() { status_json | python3 -c "import json,sys; s=json.load(sys.stdin); sys.exit(0 if ($1) else 1)" 2>/dev/null; }
status_field() { status_json | python3 -c "import json,sys; s=json.load(sys.stdin); print($1)" 2>/dev/null; }
mwdd_journal() { journalctl -b -u mwdd.service --no-pager -o cat 2>/dev/null; }
count_in_journal() { mwdd_journal | grep -c -- "$1"; }
# A command run inside mwdd.service's cgroup (as root, without the rest of the
# sandbox): what systemd attaches to that cgroup (the BPF IP and device
# filters) applies to it as it does to the daemon.
in_unit_cgroup() {
  sh -c 'echo $$ >/sys/fs/cgroup/system.slice/mwdd.service/cgroup.procs && exec "$@"' sh "$@"
}
unsupported() { journalctl -b --no-pager -o cat | grep -m1 -iE "$1"; }
# web_get PATH: mwd-web's answer on 127.0.0.1:8080 (its packaged [web] bind and port).
web_get() {
  python3 - "http://127.0.0.1:8080$1" <<'PY' 2>/dev/null
import sys, urllib.request
with urllib.request.urlopen(sys.argv[1], timeout=5) as r:
    sys.stdout.write(r.read().decode("utf-8"))
PY
}
# web_health_is STATE: true when mwd-web's /healthz says upstream STATE.
web_health_is() { web_get /healthz | python3 -c "import json,sys; sys.exit(0 if json.load(sys.stdin)['upstream'] == '$1' else 1)" 2>/dev/null; }
web_pid() { prop mwd-web.service MainPID; }
uplink_pid() { prop mwd-uplink.service MainPID; }
uplink_journal() { journalctl -b -u mwd-uplink.service --no-pager -o cat 2>/dev/null; }

step "guest: up $(cut -d' ' -f1 /proc/uptime) s, $(uname -sr), $(systemctl --version | head -1), PID 1 is $(cat /proc/1/comm)"
[ "$(cat /proc/1/comm)" = systemd ] || { bad "PID 1 is systemd"; finish; }
findmnt -n -o SOURCE,FSTYPE / | grep -q '^/dev/ubda ext4$'
r=$?
check "the guest's root is its own image ($(findmnt -n -o SOURCE,FSTYPE /)), not the host's" $r

step "install the package"
deb=$share/mwdd.deb
t=$SECONDS
DEBIAN_FRONTEND=noninteractive dpkg -i "$deb" >"$share/dpkg.log" 2>&1
rc=$?; [ $rc -eq 0 ] || cat "$share/dpkg.log"
check "dpkg -i $(dpkg-deb -f "$deb" Package)_$(dpkg-deb -f "$deb" Version) under systemd (exit $rc, $((SECONDS - t)) s)" $rc
getent passwd mwdd >/dev/null; check "postinst created the user mwdd" $?
[ -f /lib/systemd/system/mwdd.service ] || { bad "mwdd.service installed"; finish; }
getent passwd mwd-web >/dev/null; check "postinst created the user mwd-web" $?
token=$(cat /etc/mwd-web/token 2>/dev/null)
[ "$(stat -c '%a %U' /etc/mwd-web/token 2>/dev/null)" = "600 root" ] && [[ "$token" =~ ^[0-9a-f]{48}$ ]]
check "postinst made /etc/mwd-web/token (48 hex digits, $(stat -c '%a %U' /etc/mwd-web/token 2>/dev/null))" $?
for u in mwdd.service mwd-web.service mwd-uplink.service; do
  e=$(systemctl is-enabled "$u" 2>/dev/null); a=$(systemctl is-active "$u" 2>/dev/null)
  [ "$e" = disabled ] && [ "$a" = inactive ]
  check "$u is neither enabled nor started by the installation ($e, $a)" $?
done
mwdd_uid=$(id -u mwdd); mwdd_gid=$(id -g mwdd); dialout_gid=$(getent group dialout | cut -d: -f3)

# The guest's test network: loopback only (the guest has no other interface, so
# nothing can leave it), plus 192.0.2.0/24 (TEST-NET-1) on lo as the
# "non-loopback" addresses.
ip addr add 192.0.2.2/24 dev lo
ip -4 -o addr show | grep -v ' lo ' | grep -q . && bad "the guest has no interface but lo"
$probe listen 0.0.0.0 10002 >"$share/listener.log" 2>&1 &
wait_for 5 grep -q listening "$share/listener.log"

# A serial device outside DeviceAllow=: the legacy pty ttyp0 (char major 3,
# "ttyp" in /proc/devices; the unit allows ttyS, ttyUSB and, as systemd always
# does, pts). With its master held open it opens like any tty, given the same
# owner and mode as the pty the daemon does use.
exec 8<>/dev/ptyp0
chgrp dialout /dev/ttyp0 && chmod 0660 /dev/ttyp0
say "     $(ls -l /dev/ttyp0)"
# The unit's user and groups (User=, Group=, SupplementaryGroups=dialout).
control=$(setpriv --reuid=mwdd --regid=mwdd --groups="$dialout_gid,$mwdd_gid" -- $probe open /dev/ttyp0)
[ "$control" = opened ]
check "control: user mwdd (group dialout) opens /dev/ttyp0 outside the unit ($control)" $?

cat >/etc/mwdd/mwdd.toml <<EOF
# The guest test's configuration: the tool on a pty, the PLC's RTU slave on a
# device outside DeviceAllow=, WITS on all addresses (IPAddressDeny= applies).
[link]
kind = "rtu"
[rtu]
device = "/run/mwd-sim/tool.pty"
baud = 115200
parity = "E"
poll_rate_hz = 20
[reference]
mode = "sweep-mean"
[display]
socket = "/run/mwdd/display.sock"
mode = "0660"
group = "mwdd"
[state]
directory = "/var/lib/mwdd"
min_interval_s = 0
max_interval_s = 0
[plc]
enabled = true
[plc_rtu]
enabled = true
device = "/dev/ttyp0"
[wits]
enabled = true
bind = "0.0.0.0"
port = 10001
[log]
level = "info"
EOF
/usr/sbin/mwdd --check-config --config /etc/mwdd/mwdd.toml >/dev/null
check "the guest configuration passes --check-config" $?

step "systemctl start mwdd (before the tool is there)"
systemctl start mwdd.service
rc=$?
check "systemctl start mwdd (exit $rc)" $rc
[ "$(prop mwdd.service ActiveState)" = active ] || { bad "mwdd.service active"; systemctl status mwdd --no-pager; finish; }
pid=$(main_pid)
st=/proc/$pid/status
grep -E '^(Uid|Gid|Groups|Seccomp|NoNewPrivs|CapEff|CapBnd):' "$st" | sed 's/^/     /' | tee -a "$results"
awk -v u="$mwdd_uid" '/^Uid:/ { exit !($2 == u && $3 == u && $4 == u && $5 == u) }' "$st"
check "the daemon (PID $pid) runs as user mwdd (uid $mwdd_uid: real, effective, saved, fs)" $?
awk -v g="$dialout_gid" '/^Groups:/ { for (i = 2; i <= NF; i++) if ($i == g) f = 1 } END { exit !f }' "$st"
check "its supplementary groups include dialout ($dialout_gid)" $?
grep -q '^Seccomp:[[:space:]]*2$' "$st"; check "/proc/$pid/status shows Seccomp: 2 (a filter)" $?
grep -q '^NoNewPrivs:[[:space:]]*1$' "$st"; check "NoNewPrivs: 1" $?
grep -q '^CapEff:[[:space:]]*0*$' "$st" && grep -q '^CapBnd:[[:space:]]*0*$' "$st"
check "no capabilities (CapEff and CapBnd 0)" $?
systemctl is-active -q mwdd-plc.socket; check "mwdd-plc.socket is active alongside" $?

step "the tool on a pty passed in"
install -d -m 0755 /run/mwd-sim
mwd-sim rtu --pty /run/mwd-sim/tool.pty --baud 115200 >"$share/sim.log" 2>&1 &
sim_pid=$!
wait_for 10 test -e /run/mwd-sim/tool.pty
pts=$(readlink -f /run/mwd-sim/tool.pty)
chgrp dialout "$pts" && chmod 0660 "$pts"
check "mwd-sim made its pty ($pts, now root:dialout 0660, as udev makes a serial adapter)" $?
wait_for 30 status_is 's["link"]["state"] == "up" and s["frames"] > 0'
r=$?
check "the daemon opened the pty (DeviceAllow= lets pts through): link up, $(status_field 's["frames"]') frames" $r

step "a device outside DeviceAllow="
wait_for 15 sh -c 'journalctl -b -u mwdd.service --no-pager -o cat | grep -q "plc_rtu: cannot open /dev/ttyp0"'
line=$(mwdd_journal | grep -m1 "plc_rtu: cannot open /dev/ttyp0")
if echo "$line" | grep -q 'Operation not permitted'; then
  ok "the daemon cannot open /dev/ttyp0: \"$line\" (EPERM is the device filter; DAC would say EACCES)"
elif why=$(unsupported 'device (control|policy|access).*not supported|BPF device'); then
  say "not applied here: DeviceAllow=/DevicePolicy= (systemd: $why)"
else
  bad "the daemon's open of /dev/ttyp0 is refused with EPERM (journal: ${line:-nothing})"
fi
res=$(in_unit_cgroup $probe open /dev/ttyp0)
[ "$res" = "errno EPERM" ]
check "a process in mwdd.service's cgroup, as root, cannot open /dev/ttyp0 either ($res)" $?
res=$(in_unit_cgroup $probe open /dev/null)
[ "$res" = opened ]; check "... but opens /dev/null, which systemd always allows ($res)" $?

step "IP: loopback only"
res=$($probe udp 192.0.2.1 10003)
[ "$res" = sent ]; check "control: outside the unit, a UDP datagram to 192.0.2.1 is sent ($res)" $?
res=$($probe connect 192.0.2.1 10002)
[ "$res" = connected ]; check "control: outside the unit, a TCP connect to 192.0.2.1:10002 succeeds ($res)" $?
res=$(in_unit_cgroup $probe udp 192.0.2.1 10003)
res_tcp=$(in_unit_cgroup $probe connect 192.0.2.1 10002 --timeout 3)
if [ "$res" = "errno EPERM" ] && [ "$res_tcp" = timeout ]; then
  ok "in mwdd.service's cgroup, traffic to 192.0.2.1 is refused before it leaves: a datagram fails with $res, a TCP connect never completes ($res_tcp: the SYN is dropped; TCP retries it, so connect() gets no error)"
elif why=$(unsupported 'BPF firewalling not supported|firewall.*not supported'); then
  say "not applied here: IPAddressDeny=/IPAddressAllow= (systemd: $why)"
else
  bad "in mwdd.service's cgroup traffic to 192.0.2.1 is refused (UDP: $res, TCP: $res_tcp)"
fi
res=$(in_unit_cgroup $probe connect 127.0.0.1 10002)
[ "$res" = connected ]; check "... and one to 127.0.0.1:10002 succeeds (IPAddressAllow=localhost: $res)" $?
res=$($probe connect 127.0.0.1 10001 --read)
case $res in "connected read "[1-9]*) true ;; *) false ;; esac
check "the daemon's own WITS port 10001 (bound to 0.0.0.0) serves a client from 127.0.0.1 ($res)" $?
res=$($probe connect 192.0.2.2 10001 --source 192.0.2.2 --timeout 2)
res_control=$($probe connect 192.0.2.2 10002 --source 192.0.2.2 --timeout 2)
[ "$res" = timeout ] && [ "$res_control" = connected ]
check "... but not one from 192.0.2.2 ($res; the same from 192.0.2.2 to a listener outside the unit: $res_control)" $?

step "the fit, saved"
wait_for 60 status_is 's["has_fit"] and s["fits"] > 0'
r=$?
check "the daemon refits after a full rotation ($(status_field 's["fits"]') fits)" $r
wait_for 10 test -s /var/lib/mwdd/fit.json
check "the fit is saved in /var/lib/mwdd (StateDirectory=)" $?

step "SIGSTOP: the watchdog"
old=$(main_pid); restarts=$(prop mwdd.service NRestarts)
kill -STOP "$old"; t=$SECONDS
sleep 0.5
grep -q '^State:[[:space:]]*T' "/proc/$old/status"
r=$?
check "the daemon (PID $old) is stopped: $(grep '^State:' "/proc/$old/status")" $r
# The fit it saved last (it writes no more while stopped): fit.json is JSON
# and a final "#crc32=" line.
saved=$(python3 -c 'import json,sys; t=open(sys.argv[1]).read(); print(json.loads(t[:t.rindex("#crc32=")])["fit"]["id"])' \
        /var/lib/mwdd/fit.json)
wait_for 40 sh -c "p=\$(systemctl show -P MainPID mwdd.service); [ \"\$p\" != 0 ] && [ \"\$p\" != $old ] && [ \"\$(systemctl show -P ActiveState mwdd.service)\" = active ]"
r=$?; new=$(main_pid)
check "systemd killed and restarted it (PID $old -> $new, $((SECONDS - t)) s after the SIGSTOP)" $r
[ "$(prop mwdd.service NRestarts)" -gt "$restarts" ]; r=$?; check "NRestarts counts it ($(prop mwdd.service NRestarts))" $r
why=$(journalctl -b -u mwdd.service --no-pager -o cat | grep -E -m2 "Watchdog timeout|Killing process $old .*SIGABRT" | paste -sd' ')
case $why in *"Watchdog timeout"*"Killing process $old"*) true ;; *) false ;; esac
check "the journal says systemd did it: \"$why\"" $?
[ ! -d "/proc/$old" ]; check "the stopped process is gone" $?
restored_line() { journalctl -b _PID="$new" --no-pager -o cat | grep -m1 "restored fit"; }
wait_for 10 restored_line >/dev/null
line=$(restored_line)
[ -n "$saved" ] && [ "$line" = "restored fit $saved from /var/lib/mwdd/fit.json" ]
check "the new process restored the saved fit $saved: \"$line\"" $?
wait_for 10 status_is 's["has_fit"]'; check "... and reports it (has_fit)" $?

step "mwdd-plc.socket: activation on port 502"
systemctl stop mwdd.service
[ "$(prop mwdd.service ActiveState)" = inactive ]; check "mwdd.service stopped" $?
systemctl is-active -q mwdd-plc.socket; check "mwdd-plc.socket still listens" $?
grep -q ':01F6 00000000:0000 0A' /proc/net/tcp; check "127.0.0.1:502 is listening (held by systemd)" $?
res=$($probe modbus 127.0.0.1 502 --timeout 30)
echo "$res" | grep -qE '^regs ([0-9]+ ){3}1 '
check "a Modbus-TCP read on 127.0.0.1:502 starts the service and is answered by it (map version 1: $res)" $?
[ "$(prop mwdd.service ActiveState)" = active ]; check "mwdd.service active again, started by the connection" $?
! grep -q ':05DE 00000000:0000 0A' /proc/net/tcp
check "the daemon uses the socket passed in: it has not bound its own port 1502" $?

step "systemctl reload"
pid=$(main_pid); n=$(count_in_journal "reloaded /etc/mwdd/mwdd.toml")
timeout 60 systemctl reload mwdd.service; rc=$?
check "systemctl reload mwdd (exit $rc)" $rc
[ $rc -eq 0 ] || journalctl -b -u mwdd.service --no-pager -o cat | grep -iE 'reload|kill' | tail -n 5 | sed 's/^/     /' | tee -a "$results"
wait_for 10 sh -c "[ \$(journalctl -b -u mwdd.service --no-pager -o cat | grep -c 'reloaded /etc/mwdd/mwdd.toml') -gt $n ]"
check "the daemon re-read its configuration (journal: reloaded /etc/mwdd/mwdd.toml)" $?
[ "$(main_pid)" = "$pid" ] && [ "$(prop mwdd.service ActiveState)" = active ]
check "same process (PID $pid), still active" $?
sed -i 's/^level = "info"/level = "error"/' /etc/mwdd/mwdd.toml
n=$(count_in_journal "reloaded /etc/mwdd/mwdd.toml")
timeout 60 systemctl reload mwdd.service && sleep 2 &&
  [ "$(count_in_journal "reloaded /etc/mwdd/mwdd.toml")" -eq "$n" ]
check "after a reload with [log] level = \"error\", its notice is no longer logged (the level is applied)" $?
echo 'this is not TOML' >>/etc/mwdd/mwdd.toml
timeout 60 systemctl reload mwdd.service
wait_for 10 sh -c 'journalctl -b -u mwdd.service --no-pager -o cat | grep -q "reload refused"'
check "a broken configuration is refused on reload (journal: reload refused)" $?
[ "$(main_pid)" = "$pid" ]; check "... and the daemon keeps running (PID $pid)" $?
sed -i -e '/^this is not TOML$/d' -e 's/^level = "error"/level = "info"/' /etc/mwdd/mwdd.toml
timeout 60 systemctl reload mwdd.service

step "journald: the priorities"
journalctl -b -u mwdd.service -o json --no-pager >"$share/mwdd-journal.json"
python3 - "$share/mwdd-journal.json" >>"$results" <<'PY'
import json, sys
lines = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
own = [e for e in lines if e.get("SYSLOG_IDENTIFIER") == "mwdd"]
expect = [("plc_rtu: cannot open /dev/ttyp0", "3"), ("reload refused", "3"),
          ("; retrying", "4"), (" started: ", "5"), ("restored fit", "5"), ("reloaded /etc/mwdd", "5")]
bad = 0
for text, prio in expect:
    found = [e for e in own if text in e.get("MESSAGE", "")]
    got = sorted({e.get("PRIORITY") for e in found})
    if found and got == [prio]:
        print("ok   journal: \"%s\" at priority %s" % (text, prio))
    else:
        print("FAIL journal: \"%s\" at priority %s (found %d, priorities %s)" % (text, prio, len(found), got))
        bad = 1
raw = [e["MESSAGE"] for e in own if isinstance(e.get("MESSAGE"), str) and e["MESSAGE"][:1] == "<"]
if raw:
    print("FAIL journal: %d lines with the <N> prefix left in, e.g. %s" % (len(raw), raw[0]))
    bad = 1
else:
    print("ok   journal: %d lines from mwdd, none with the <N> prefix left in; priorities %s"
          % (len(own), " ".join(sorted({e.get("PRIORITY", "?") for e in own}))))
sys.exit(bad)
PY
[ $? -eq 0 ] || fail=1
grep '^FAIL journal' "$results" >&2

step "mwd-web.service with mwdd.service"
# Commands on, with the token from systemd's credential (LoadCredential=):
# mwd-web refuses to start with commands on and no readable token.
sed -i '/^\[commands\]/,/^\[/s/^enabled = false/enabled = true/' /etc/mwd-web/mwd-web.toml
timeout 60 systemctl start mwd-web.service
rc=$?
check "systemctl start mwd-web (exit $rc)" $rc
[ "$(prop mwd-web.service ActiveState)" = active ]; r=$?
check "mwd-web.service active (Type=notify: it said READY=1)" $r
[ $r -eq 0 ] || systemctl status mwd-web --no-pager | sed 's/^/     /' | tee -a "$results"
wpid=$(web_pid); wst=/proc/$wpid/status
web_uid=$(id -u mwd-web)
awk -v u="$web_uid" '/^Uid:/ { exit !($2 == u && $3 == u && $4 == u && $5 == u) }' "$wst"
check "mwd-web (PID $wpid) runs as user mwd-web (uid $web_uid: real, effective, saved, fs)" $?
check_client_sandbox "$wst"
wait_for 15 web_health_is connected
check "GET /healthz: upstream connected ($(web_get /healthz))" $?
web_get / | grep -q 'app.js'; check "GET /: the page" $?
score=$(systemd-analyze security mwd-web.service --no-pager 2>/dev/null | sed -n 's/.*Overall exposure level for mwd-web\.service: \([0-9.]*\).*/\1/p')
[ -n "$score" ] && awk -v s="$score" 'BEGIN { exit !(s <= 2.0) }'
check "systemd-analyze security mwd-web.service on the running system: ${score:-none} <= 2.0" $?
journalctl -b -u mwd-web.service --no-pager -o cat | grep -q 'serving http://127.0.0.1:8080/ .*; commands on'
check "commands on: mwd-web read the token from its credential (journal: $(journalctl -b -u mwd-web.service --no-pager -o cat | grep -m1 'serving'))" $?

step "mwd-uplink.service with mwdd.service (no broker it may reach)"
# As installed, [site] rig and well are not set: the start fails in
# ExecStartPre (--check-config), with the reason in the journal.
timeout 30 systemctl start mwd-uplink.service
rc=$?
[ $rc -ne 0 ] && uplink_journal | grep -Eq 'site\.rig: is required|\[site\] rig:? is required'
check "systemctl start mwd-uplink with the shipped configuration fails (exit $rc; journal: $(uplink_journal | grep -m1 -Eo '(site\.rig|\[site\] rig):? is required.{0,20}'))" $?
timeout 30 systemctl stop mwd-uplink.service; systemctl reset-failed mwd-uplink.service 2>/dev/null
# Set as a technician would, with the broker on 192.0.2.1: the probe's
# listener (port 10002) answers there outside the unit, but the unit admits
# loopback only (no --ip-allow drop-in). keepalive_s = 5: the CONNACK wait
# is then 10 s.
sed -i -e 's/^#rig = .*/rig = "guest-rig"/' -e 's/^#well = .*/well = "guest-well"/' \
       -e 's/^host = .*/host = "192.0.2.1"/' -e 's/^#port = 1883 .*/port = 10002/' \
       -e 's/^keepalive_s = .*/keepalive_s = 5/' /etc/mwd-uplink/mwd-uplink.toml
setpriv --reuid=mwd-uplink --regid=mwd-uplink --init-groups -- \
  mwd-uplink --check-config --config /etc/mwd-uplink/mwd-uplink.toml >/dev/null
check "mwd-uplink --check-config (as mwd-uplink) accepts it with rig and well set" $?
[ -f /etc/mwd-uplink/password ] && [ ! -s /etc/mwd-uplink/password ] &&
  [ "$(stat -c '%a %U' /etc/mwd-uplink/password)" = "600 root" ]
check "postinst made /etc/mwd-uplink/password empty, $(stat -c '%a %U' /etc/mwd-uplink/password 2>/dev/null) (for LoadCredential=)" $?
timeout 30 systemctl start mwd-uplink.service
rc=$?
[ $rc -eq 0 ] && [ "$(prop mwd-uplink.service ActiveState)" = active ]; r=$?
check "systemctl start mwd-uplink (exit $rc): active (Type=notify: it said READY=1)" $r
[ $r -eq 0 ] || systemctl status mwd-uplink --no-pager | sed 's/^/     /' | tee -a "$results"
upid=$(uplink_pid); ust=/proc/$upid/status
res=$($probe connect 192.0.2.1 10002 --timeout 2)
[ "$res" = connected ]; check "control: outside the unit, 192.0.2.1:10002 accepts a connection ($res)" $?
# (held by mwd-uplink's worker, a child of the main process: matched by name)
syn_sent() { ss -Htnp state syn-sent dst 192.0.2.1 2>/dev/null | grep -q '(("mwd-uplink",'; }
wait_for 5 syn_sent
check "in the unit, mwd-uplink's connection to 192.0.2.1:10002 stays in SYN-SENT (IPAddressDeny= drops the SYN: $(ss -Htn state syn-sent dst 192.0.2.1 2>/dev/null | head -1 | tr -s ' '))" $?
uplink_uid=$(id -u mwd-uplink); uplink_gid=$(id -g mwd-uplink)
awk -v u="$uplink_uid" '/^Uid:/ { exit !($2 == u && $3 == u && $4 == u && $5 == u) }' "$ust" &&
  awk -v g="$uplink_gid" '/^Gid:/ { exit !($2 == g && $3 == g) }' "$ust"
check "mwd-uplink (PID $upid) runs as user and group mwd-uplink (uid $uplink_uid, gid $uplink_gid)" $?
check_client_sandbox "$ust"
cred=/run/credentials/mwd-uplink.service/mwd-uplink-password
[ -f "$cred" ] && [ ! -s "$cred" ]
check "its credential mwd-uplink-password is there, empty ($(stat -c '%s bytes, %a %U' "$cred" 2>/dev/null))" $?
wait_for 10 sh -c 'journalctl -b -u mwd-uplink.service --no-pager -o cat | grep -q "connected to mwdd.s display socket"'
check "it connects to mwdd's display socket (journal: $(uplink_journal | grep -m1 "connected to mwdd's display socket"))" $?
[ "$(stat -c '%a %U %G' /var/lib/mwd-uplink 2>/dev/null)" = "750 mwd-uplink mwd-uplink" ]
check "its state directory /var/lib/mwd-uplink (StateDirectory=, $(stat -c '%a %U:%G' /var/lib/mwd-uplink 2>/dev/null))" $?
wait_for 10 test -s /var/lib/mwd-uplink/cursor.json
[ $? -eq 0 ] && [ "$(stat -c '%a %U' /var/lib/mwd-uplink/cursor.json)" = "600 mwd-uplink" ]
check "it keeps its cursor there ($(stat -c '%a %U' /var/lib/mwd-uplink/cursor.json 2>/dev/null): $(head -c 100 /var/lib/mwd-uplink/cursor.json 2>/dev/null))" $?
score=$(systemd-analyze security mwd-uplink.service --no-pager 2>/dev/null | sed -n 's/.*Overall exposure level for mwd-uplink\.service: \([0-9.]*\).*/\1/p')
[ -n "$score" ] && awk -v s="$score" 'BEGIN { exit !(s <= 2.0) }'
check "systemd-analyze security mwd-uplink.service on the running system: ${score:-none} <= 2.0" $?
fail_line() { uplink_journal | grep -m1 'cannot connect to the MQTT broker 192.0.2.1:10002'; }
wait_for 15 fail_line >/dev/null
line=$(fail_line)
case $line in *"; next attempt in "*) true ;; *) false ;; esac
check "the broker is not reached and mwd-uplink says so: \"$line\"" $?
# The kernel drops the SYN silently (connect() never fails with EPERM here),
# so the hint must come with the attempt that nothing answered.
case $line in *"IPAddressAllow="*"--ip-allow"*) true ;; *) false ;; esac
check "... naming IPAddressAllow= and mwd-uplink --ip-allow (no EPERM from connect() on $(uname -r): the SYN is dropped)" $?
[ "$(uplink_pid)" = "$upid" ] && [ "$(prop mwd-uplink.service ActiveState)" = active ]
check "mwd-uplink keeps running meanwhile (PID $upid), and retries" $?
# A password for the upgrade's restart to load (LoadCredential=).
(umask 0077; echo 'guest-password' >/etc/mwd-uplink/password)

step "an upgrade restarts the running services"
# What dpkg runs at the end of an upgrade from 0.1.0-1: postinst configure
# with the old version (a second dpkg -i would do the same, at a minute of
# unpacking in this guest).
mpid=$(main_pid); wpid=$(web_pid); upid=$(uplink_pid)
t=$SECONDS
/var/lib/dpkg/info/mwdd.postinst configure 0.1.0-1 >"$share/postinst-upgrade.log" 2>&1
rc=$?; [ $rc -eq 0 ] || cat "$share/postinst-upgrade.log"
check "postinst configure 0.1.0-1, as on an upgrade (exit $rc, $((SECONDS - t)) s)" $rc
[ "$(cat /etc/mwd-web/token 2>/dev/null)" = "$token" ]; check "the token is kept" $?
[ "$(prop mwd-web.service ActiveState)" = active ] && [ "$(web_pid)" != "$wpid" ] &&
  [ "$(prop mwdd.service ActiveState)" = active ] && [ "$(main_pid)" != "$mpid" ]
check "mwdd.service (PID $mpid -> $(main_pid)) and mwd-web.service (PID $wpid -> $(web_pid)) were restarted" $?
[ "$(prop mwd-uplink.service ActiveState)" = active ] && [ "$(uplink_pid)" != "$upid" ]
check "mwd-uplink.service was restarted too (PID $upid -> $(uplink_pid))" $?
[ "$(cat /run/credentials/mwd-uplink.service/mwd-uplink-password 2>/dev/null)" = guest-password ]
check "... and now has /etc/mwd-uplink/password as its credential (LoadCredential=, not the empty fallback)" $?
wait_for 15 web_health_is connected
check "mwd-web is connected to the new mwdd (/healthz)" $?

step "mwd-web over HTTPS, the key where rig-technician.md puts it"
if [ -f "$share/tls-cert.pem" ] && [ -f "$share/tls-key.pem" ]; then
  install -d -o root -g mwd-web -m 0750 /etc/mwd-web/tls
  install -o root -g mwd-web -m 0644 "$share/tls-cert.pem" /etc/mwd-web/tls/cert.pem
  install -o root -g mwd-web -m 0640 "$share/tls-key.pem" /etc/mwd-web/tls/key.pem
  sed -i -e 's|^tls_certificate = ""|tls_certificate = "/etc/mwd-web/tls/cert.pem"|' \
         -e 's|^tls_key = ""|tls_key = "/etc/mwd-web/tls/key.pem"|' /etc/mwd-web/mwd-web.toml
  timeout 60 systemctl restart mwd-web.service
  rc=$?
  [ $rc -eq 0 ] && [ "$(prop mwd-web.service ActiveState)" = active ]
  check "systemctl restart mwd-web with tls_certificate and tls_key in /etc/mwd-web/tls (exit $rc)" $?
  https_health() {
    python3 - https://127.0.0.1:8080/healthz /etc/mwd-web/tls/cert.pem <<'PY' 2>/dev/null
import json, ssl, sys, urllib.request
ctx = ssl.create_default_context(cafile=sys.argv[2])
with urllib.request.urlopen(sys.argv[1], timeout=5, context=ctx) as r:
    h = json.load(r)
print(h["upstream"])
sys.exit(0 if h["upstream"] == "connected" else 1)
PY
  }
  wait_for 15 https_health >/dev/null
  check "GET https://127.0.0.1:8080/healthz, the certificate verified: upstream $(https_health)" $?
  ! web_get /healthz >/dev/null; check "... and plain HTTP is no longer served" $?
else
  say "not applied here: HTTPS (the host made no test certificate: no openssl there)"
fi

step "stop"
timeout 60 systemctl stop mwd-uplink.service
[ "$(prop mwd-uplink.service ActiveState)" = inactive ] && uplink_journal | grep -q 'stopping: saving the cursor'
check "systemctl stop mwd-uplink (journal: stopping: saving the cursor)" $?
timeout 60 systemctl stop mwd-web.service
[ "$(prop mwd-web.service ActiveState)" = inactive ] &&
  journalctl -b -u mwd-web.service --no-pager -o cat | grep -q 'stopping (SIGTERM)'
check "systemctl stop mwd-web (journal: stopping (SIGTERM))" $?
timeout 60 systemctl stop mwdd.service mwdd-plc.socket
[ "$(prop mwdd.service ActiveState)" = inactive ]; check "systemctl stop mwdd" $?
mwdd_journal | grep -q "mwdd stopped"; check "it stopped cleanly (journal: mwdd stopped)" $?
kill "$sim_pid" 2>/dev/null
finish
