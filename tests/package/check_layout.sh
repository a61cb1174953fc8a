#!/usr/bin/env bash
# The unpacked .deb (from build_package.sh) has every file where Debian and
# systemd look for it, the configuration as a conffile, sane dependencies and
# maintainer scripts.
#     check_layout.sh OUT_DIR SOURCE_DIR
set -u
out=$1; src=$2; root=$out/root; control=$out/control
fail=0
check() { if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1"; fail=1; fi; }
has() { [ -e "$root$1" ]; check "ships $1" $?; }

# Find a file in either the /lib or the /usr/lib form (usr-merged or not).
for f in /usr/sbin/mwdd /usr/bin/mwdctl /usr/bin/mwd-sim \
         /etc/mwdd/mwdd.toml \
         /lib/systemd/system/mwdd.service /lib/systemd/system/mwdd-plc.socket \
         /usr/lib/sysusers.d/mwdd.conf /usr/lib/modules-load.d/mwdd.conf \
         /lib/udev/rules.d/60-mwdd-serial.rules \
         /usr/share/doc/mwdd/README.md \
         /usr/share/doc/mwdd/examples/80-mwdd-can.network \
         /usr/share/doc/mwdd/examples/61-mwd-tool.rules; do
  has "$f"
done
# Every document of the checkout (docs/*.md) and every example configuration.
for f in "$src"/docs/*.md; do has "/usr/share/doc/mwdd/$(basename "$f")"; done
for f in "$src"/config/examples/*.toml; do has "/usr/share/doc/mwdd/examples/$(basename "$f")"; done
for f in usr/sbin/mwdd usr/bin/mwdctl usr/bin/mwd-sim; do
  [ -x "$root/$f" ] && file -b "$root/$f" | grep -q 'ELF.*stripped' && ! file -b "$root/$f" | grep -q 'not stripped'
  check "/$f is a stripped executable" $?
done
# Nothing outside the expected trees (a stray /usr/local, /usr/etc or /bin/mwdd).
stray=$(cd "$root" && find . -type f | grep -Ev '^\./(usr/(s?bin|lib/(sysusers|modules-load)\.d|share/doc/mwdd)|etc/mwdd|lib/(systemd/system|udev/rules\.d))/' || true)
[ -z "$stray" ]; check "no file outside the expected directories ${stray:+(found: $stray)}" $?

# Control data.
grep -qx '/etc/mwdd/mwdd.toml' "$control/conffiles" 2>/dev/null; check "/etc/mwdd/mwdd.toml is a conffile" $?
for s in postinst prerm postrm; do
  [ -x "$control/$s" ] && sh -n "$control/$s"; check "$s is an executable, valid shell script" $?
done
grep -q 'systemd-sysusers' "$control/postinst"; check "postinst runs systemd-sysusers" $?
grep -q '\[ -d /run/systemd/system \]' "$control/postinst"; check "postinst guards systemctl on a running systemd" $?
depends=$(sed -n 's/^Depends: //p' "$control/control")
echo "     Depends: $depends"
for d in libmodbus5 libsystemd0 libc6 libstdc++6 systemd; do
  grep -q "\b$d\b" <<<"$depends"; check "depends on $d" $?
done
grep -q '^Package: mwdd$' "$control/control"; check "package name mwdd" $?

# The installed configuration is the shipped one with the display socket given
# to the mwdd group, mode 0660 (so its members can run `mwdctl watch`), and valid.
conf=$root/etc/mwdd/mwdd.toml
sed -n '/^\[display\]/,/^\[/p' "$conf" | grep -Eq '^group = "mwdd"'; check "[display] group = \"mwdd\"" $?
sed -n '/^\[display\]/,/^\[/p' "$conf" | grep -Eq '^mode = "0660"'; check "[display] mode = \"0660\"" $?
grep -q '^socket = "/run/mwdd/display.sock"' "$conf"; check "[display] socket in /run/mwdd (RuntimeDirectory)" $?
grep -q '^directory = "/var/lib/mwdd"' "$conf"; check "[state] directory is /var/lib/mwdd (StateDirectory)" $?
"$root/usr/sbin/mwdd" --check-config --config "$conf" >/dev/null; check "the packaged mwdd --check-config accepts it" $?

# The sysusers entry and the unit agree on the user.
grep -Eq '^u[[:space:]]+mwdd[[:space:]]' "$root/usr/lib/sysusers.d/mwdd.conf"; check "sysusers.d creates the user mwdd" $?
if command -v systemd-sysusers >/dev/null; then
  sroot=$(mktemp -d); mkdir -p "$sroot/etc"
  systemd-sysusers --root="$sroot" --dry-run "$root/usr/lib/sysusers.d/mwdd.conf" 2>&1 |
    grep -q "Creating user 'mwdd'"
  check "systemd-sysusers --dry-run would create user and group mwdd" $?
  rm -rf "$sroot"
fi
unit=$root/lib/systemd/system/mwdd.service
for l in 'Type=notify' 'User=mwdd' 'SupplementaryGroups=dialout' 'RuntimeDirectory=mwdd' 'StateDirectory=mwdd' \
         'ConfigurationDirectory=mwdd' 'ExecStart=/usr/sbin/mwdd --config /etc/mwdd/mwdd.toml' 'Restart=on-failure' \
         'DevicePolicy=closed' 'DeviceAllow=char-ttyUSB rw' 'DeviceAllow=char-ttyS rw' 'UMask=0077' \
         'Sockets=mwdd-plc.socket'; do
  grep -qx "$l" "$unit"; check "mwdd.service: $l" $?
done
grep -Eq '^WatchdogSec=[1-9]' "$unit"; check "mwdd.service: WatchdogSec is set" $?
grep -q '^DynamicUser' "$unit"; [ $? -ne 0 ]; check "mwdd.service: no DynamicUser (a static user owns the socket group)" $?
sock=$root/lib/systemd/system/mwdd-plc.socket
grep -qx 'FileDescriptorName=plc' "$sock"; check "mwdd-plc.socket: FileDescriptorName=plc" $?
grep -Eq '^ListenStream=(.*:)?502$' "$sock"; check "mwdd-plc.socket: port 502" $?
grep -q 'latency_timer}="1"' "$root/lib/udev/rules.d/60-mwdd-serial.rules"; check "udev rule sets the FTDI latency_timer to 1 ms" $?
net=$root/usr/share/doc/mwdd/examples/80-mwdd-can.network
grep -qx 'BitRate=500K' "$net" && grep -qx 'RestartSec=100ms' "$net"; check "networkd example: BitRate=500K, RestartSec=100ms" $?

[ $fail -eq 0 ] && echo "package layout: all checks passed"
exit $fail
