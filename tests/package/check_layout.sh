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
for f in /usr/sbin/mwdd /usr/bin/mwdctl /usr/bin/mwd-sim /usr/bin/mwd-web /usr/bin/mwd-uplink \
         /etc/mwdd/mwdd.toml /etc/mwd-web/mwd-web.toml /etc/mwd-uplink/mwd-uplink.toml \
         /lib/systemd/system/mwdd.service /lib/systemd/system/mwdd-plc.socket \
         /lib/systemd/system/mwd-web.service /usr/share/doc/mwdd/mwd-web.md \
         /lib/systemd/system/mwd-uplink.service /usr/share/man/man1/mwd-uplink.1.gz \
         /usr/lib/sysusers.d/mwdd.conf /usr/lib/modules-load.d/mwdd.conf \
         /lib/udev/rules.d/60-mwdd-serial.rules \
         /usr/share/doc/mwdd/README.md \
         /usr/share/doc/mwdd/copyright /usr/share/doc/mwdd/changelog.Debian.gz \
         /usr/share/doc/mwdd/examples/80-mwdd-can.network \
         /usr/share/doc/mwdd/examples/61-mwd-tool.rules; do
  has "$f"
done
# Every document of the checkout (docs/*.md, and its pictures docs/*.png) and
# every example configuration.
for f in "$src"/docs/*.md "$src"/docs/*.png; do
  [ -e "$f" ] && has "/usr/share/doc/mwdd/$(basename "$f")"
done
for f in "$src"/config/examples/*.toml; do has "/usr/share/doc/mwdd/examples/$(basename "$f")"; done
for f in usr/sbin/mwdd usr/bin/mwdctl usr/bin/mwd-sim usr/bin/mwd-web usr/bin/mwd-uplink; do
  [ -x "$root/$f" ] && file -b "$root/$f" | grep -q 'ELF.*stripped' && ! file -b "$root/$f" | grep -q 'not stripped'
  check "/$f is a stripped executable" $?
done
# Nothing outside the expected trees (a stray /usr/local, /usr/etc or /bin/mwdd).
stray=$(cd "$root" && find . -type f | grep -Ev '^\./(usr/(s?bin|lib/(sysusers|modules-load)\.d|share/(doc/mwdd|man/man[18]|lintian/overrides))|etc/mwdd|etc/mwd-web|etc/mwd-uplink|lib/(systemd/system|udev/rules\.d))/' || true)
[ -z "$stray" ]; check "no file outside the expected directories ${stray:+(found: $stray)}" $?

# A manual page for every program (section 8 for /usr/sbin, 1 for /usr/bin),
# compressed, whose NAME line names the program, and that man(1) formats
# without a warning.
for prog in "$root"/usr/sbin/* "$root"/usr/bin/*; do
  name=$(basename "$prog")
  case "$prog" in */usr/sbin/*) sec=8 ;; *) sec=1 ;; esac
  page=$root/usr/share/man/man$sec/$name.$sec.gz
  gzip -t "$page" 2>/dev/null &&
    zcat "$page" | sed -n '/^\.SH NAME/{n;p}' | sed 's/\\-/-/g' | grep -q "^$name - "
  check "man page /usr/share/man/man$sec/$name.$sec.gz (NAME: $name - ...)" $?
  if command -v man >/dev/null && [ -f "$page" ]; then
    warnings=$(LC_ALL=C.UTF-8 MANWIDTH=80 man --warnings -E UTF-8 -l -Tutf8 -Z "$page" 2>&1 >/dev/null)
    [ -z "$warnings" ]; check "man -l $name.$sec formats without warnings${warnings:+: $warnings}" $?
  fi
done
n_pages=$(find "$root/usr/share/man" -name '*.gz' 2>/dev/null | wc -l)
n_progs=$(find "$root/usr/bin" "$root/usr/sbin" -type f | wc -l)
[ "$n_pages" -eq "$n_progs" ]; check "as many man pages as programs ($n_pages, $n_progs)" $?

# The machine-readable copyright file and the Debian changelog, whose latest
# entry is this package's version, signed by the package's maintainer.
grep -q '^Format: https://www.debian.org/doc/packaging-manuals/copyright-format/1.0/' "$root/usr/share/doc/mwdd/copyright"
check "copyright is in the machine-readable format (DEP-5)" $?
version=$(sed -n 's/^Version: //p' "$control/control")
top=$(zcat "$root/usr/share/doc/mwdd/changelog.Debian.gz" 2>/dev/null | head -1)
[[ "$top" == "mwdd ($version) "* ]]; check "changelog.Debian.gz's latest entry is $version (${top:-none})" $?
maint=$(sed -n 's/^Maintainer: //p' "$control/control")
zcat "$root/usr/share/doc/mwdd/changelog.Debian.gz" 2>/dev/null | grep -m1 '^ -- ' | grep -qF -- " -- $maint  "
check "the changelog entry is signed by the Maintainer ($maint)" $?

# Control data.
grep -qx '/etc/mwdd/mwdd.toml' "$control/conffiles" 2>/dev/null; check "/etc/mwdd/mwdd.toml is a conffile" $?
grep -qx '/etc/mwd-web/mwd-web.toml' "$control/conffiles" 2>/dev/null; check "/etc/mwd-web/mwd-web.toml is a conffile" $?
grep -qx '/etc/mwd-uplink/mwd-uplink.toml' "$control/conffiles" 2>/dev/null; check "/etc/mwd-uplink/mwd-uplink.toml is a conffile" $?
n_conf=$(grep -c . "$control/conffiles" 2>/dev/null)
n_etc=$(cd "$root" && find etc -type f | wc -l)
[ "$n_conf" -eq "$n_etc" ]; check "every file in /etc is a conffile ($n_conf conffiles, $n_etc files)" $?
# Modes as dpkg installs them: programs 0755, everything else 0644, directories
# 0755, all root:root (the token is no file of the package: postinst makes it).
modes=$(dpkg-deb -c "$out/mwdd.deb" | awk '{ print $1, $2, $6 }')
for e in "-rwxr-xr-x root/root ./usr/bin/mwd-web" "-rw-r--r-- root/root ./etc/mwd-web/mwd-web.toml" \
         "-rw-r--r-- root/root ./lib/systemd/system/mwd-web.service" "drwxr-xr-x root/root ./etc/mwd-web/" \
         "-rw-r--r-- root/root ./usr/share/doc/mwdd/mwd-web.md" \
         "-rwxr-xr-x root/root ./usr/bin/mwd-uplink" "-rw-r--r-- root/root ./etc/mwd-uplink/mwd-uplink.toml" \
         "-rw-r--r-- root/root ./lib/systemd/system/mwd-uplink.service" "drwxr-xr-x root/root ./etc/mwd-uplink/" \
         "-rw-r--r-- root/root ./usr/share/man/man1/mwd-uplink.1.gz"; do
  grep -qxF -- "$e" <<<"$modes"; check "in the .deb: $e" $?
done
! grep -q '/etc/mwd-web/token' <<<"$modes"; check "the .deb ships no /etc/mwd-web/token (postinst makes a random one)" $?
! grep -q '/etc/mwd-uplink/password' <<<"$modes"; check "the .deb ships no /etc/mwd-uplink/password (postinst makes it empty)" $?
! grep -q '/var/lib/mwd-uplink' <<<"$modes"; check "the .deb ships no /var/lib/mwd-uplink (StateDirectory= makes it)" $?
for s in postinst prerm postrm; do
  [ -x "$control/$s" ] && sh -n "$control/$s"; check "$s is an executable, valid shell script" $?
done
grep -q 'systemd-sysusers' "$control/postinst"; check "postinst runs systemd-sysusers" $?
grep -q '\[ -d /run/systemd/system \]' "$control/postinst"; check "postinst guards systemctl on a running systemd" $?
# As Debian's helpers write them: units through deb-systemd-helper and
# deb-systemd-invoke, systemctl only for daemon-reload, the user from sysusers.d.
grep -q 'deb-systemd-helper update-state' "$control/postinst"; check "postinst records the units with deb-systemd-helper" $?
grep -q 'deb-systemd-invoke try-restart mwdd.service mwd-web.service mwd-uplink.service' "$control/postinst"
check "postinst restarts a running mwdd, mwd-web and mwd-uplink on upgrade (deb-systemd-invoke try-restart)" $?
grep -q '^[[:space:]]*for unit in mwdd.service mwdd-plc.socket mwd-web.service mwd-uplink.service; do' "$control/postinst"
check "postinst records all four units (mwdd.service, mwdd-plc.socket, mwd-web.service, mwd-uplink.service)" $?
grep -q 'deb-systemd-invoke stop mwd-uplink.service mwd-web.service mwdd.service mwdd-plc.socket' "$control/prerm"
check "prerm stops the units, mwdd's clients first (deb-systemd-invoke)" $?
for verb in mask purge unmask; do
  grep -q "deb-systemd-helper $verb mwdd.service mwdd-plc.socket mwd-web.service mwd-uplink.service" "$control/postrm"
  check "postrm: deb-systemd-helper $verb of all four units" $?
done
# mwd-uplink.service is neither enabled nor started by the installation (its
# configuration lacks [site] rig and well): deb-systemd-helper enables a unit
# only when the administrator had it enabled (was-enabled).
! grep -Eq '^[^#]*deb-systemd-helper (--quiet )?enable mwd-uplink' "$control/postinst"
check "postinst does not enable mwd-uplink.service (only renews an administrator's enablement)" $?
! grep -Eq '^[^#]*deb-systemd-invoke (start|restart) ' "$control/postinst"
check "postinst starts nothing (only try-restart after an upgrade)" $?
grep -q 'rm -f "${DPKG_ROOT:-}/etc/mwd-web/token"' "$control/postrm"; check "postrm purge removes /etc/mwd-web/token" $?
calls=$(cat "$control/postinst" "$control/prerm" "$control/postrm" | grep -v '^[[:space:]]*#' | grep -E '(^|;)[[:space:]]*systemctl\b' | grep -v daemon-reload || true)
[ -z "$calls" ]; check "no maintainer script calls systemctl but for daemon-reload${calls:+: $calls}" $?
! grep -qE '^[^#]*\badduser\b' "$control/postinst"; check "postinst does not call adduser" $?
# postinst's token, made in a scratch root (DPKG_ROOT, as dpkg --root sets
# it; the section runs without systemd): 48 hex digits, 0600 root, kept as
# it is on a second run; purge removes it and the then empty /etc/mwd-web.
if [ "$(id -u)" -eq 0 ]; then
  troot=$(mktemp -d); mkdir -p "$troot/etc/mwd-web"
  tok_script=$(mktemp)
  sed -n '/^# The package.s own: mwd-web.s command token/,/^fi$/p' "$control/postinst" >"$tok_script"
  DPKG_ROOT=$troot sh -e "$tok_script" configure ''
  tok=$troot/etc/mwd-web/token
  [ -f "$tok" ] && grep -Eqx '[0-9a-f]{48}' "$tok" && [ "$(stat -c '%a %U %G' "$tok")" = "600 root root" ]
  check "postinst makes /etc/mwd-web/token: 48 hex digits, 0600 root:root ($(stat -c '%a %U %G' "$tok" 2>/dev/null))" $?
  first=$(cat "$tok" 2>/dev/null)
  DPKG_ROOT=$troot sh -e "$tok_script" configure 0.1.0-1
  [ -n "$first" ] && [ "$(cat "$tok")" = "$first" ]; check "an upgrade keeps the existing token" $?
  DPKG_ROOT=$troot sh -e "$tok_script" configure '' && [ -n "$first" ] && rm -f "$tok" &&
    DPKG_ROOT=$troot sh -e "$tok_script" configure '' && [ "$(cat "$tok")" != "$first" ]
  check "a new installation makes a different token" $?
  # mwd-uplink's password file, the same way: empty, 0600 root, and what the
  # technician wrote into it is kept on an upgrade.
  mkdir -p "$troot/etc/mwd-uplink"
  pw_script=$(mktemp)
  sed -n '/^# The package.s own: mwd-uplink.s broker password file/,/^fi$/p' "$control/postinst" >"$pw_script"
  pwf=$troot/etc/mwd-uplink/password
  [ -s "$pw_script" ] && DPKG_ROOT=$troot sh -e "$pw_script" configure '' &&
    [ -f "$pwf" ] && [ ! -s "$pwf" ] && [ "$(stat -c '%a %U %G' "$pwf")" = "600 root root" ]
  check "postinst makes /etc/mwd-uplink/password: empty, 0600 root:root ($(stat -c '%s bytes, %a %U %G' "$pwf" 2>/dev/null))" $?
  echo 'technician-secret' >"$pwf"
  DPKG_ROOT=$troot sh -e "$pw_script" configure 0.1.0-1
  [ "$(cat "$pwf" 2>/dev/null)" = technician-secret ]; check "an upgrade keeps the password written into it" $?
  # postrm purge with deb-systemd-helper and systemctl replaced by stubs on
  # PATH, so that it touches nothing of this machine's own systemd state.
  stubs=$(mktemp -d)
  for t in deb-systemd-helper deb-systemd-invoke systemctl; do
    printf '#!/bin/sh\necho "%s $*" >>"%s/calls"\n' "$t" "$stubs" >"$stubs/$t"; chmod +x "$stubs/$t"
  done
  mkdir -p "$troot/var/lib/mwd-uplink" && echo '{}' >"$troot/var/lib/mwd-uplink/cursor.json"
  DPKG_ROOT=$troot PATH=$stubs:$PATH sh -e "$control/postrm" purge
  [ ! -e "$tok" ] && [ ! -e "$troot/etc/mwd-web" ]; check "postrm purge removes the token and the empty /etc/mwd-web" $?
  [ ! -e "$pwf" ] && [ ! -e "$troot/etc/mwd-uplink" ] && [ ! -e "$troot/var/lib/mwd-uplink" ]
  check "... the password file, the empty /etc/mwd-uplink and mwd-uplink's cursor in /var/lib/mwd-uplink" $?
  mkdir -p "$troot/etc/mwd-web/tls" "$troot/etc/mwd-uplink/tls" &&
    touch "$tok" "$pwf" "$troot/etc/mwd-web/tls/key.pem" "$troot/etc/mwd-uplink/tls/client.key"
  DPKG_ROOT=$troot PATH=$stubs:$PATH sh -e "$control/postrm" purge
  [ ! -e "$tok" ] && [ -e "$troot/etc/mwd-web/tls/key.pem" ] && [ ! -e "$pwf" ] &&
    [ -e "$troot/etc/mwd-uplink/tls/client.key" ]
  check "... and keeps /etc/mwd-web and /etc/mwd-uplink with what the technician put there (tls/)" $?
  rm -rf "$troot" "$tok_script" "$pw_script" "$stubs"
fi
depends=$(sed -n 's/^Depends: //p' "$control/control")
echo "     Depends: $depends"
for d in libmodbus5 libsystemd0 libssl3 libmosquitto1 libc6 libstdc++6 systemd; do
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
  # For real, on an empty root: the group mwdd is the one `u mwdd` makes (gid
  # = mwdd's uid), not one that `m mwd-web mwdd` would make first with another
  # id; mwd-web is its own user and group and a member of mwdd.
  sroot=$(mktemp -d); mkdir -p "$sroot/etc"
  systemd-sysusers --root="$sroot" "$root/usr/lib/sysusers.d/mwdd.conf" >/dev/null 2>&1
  pw() { awk -F: -v n="$1" '$1 == n { print $3 ":" $4 }' "$sroot/etc/passwd"; }
  gr() { awk -F: -v n="$1" '$1 == n { print $3 ":" $4 }' "$sroot/etc/group"; }
  mwdd_pw=$(pw mwdd); web_pw=$(pw mwd-web); mwdd_gr=$(gr mwdd); web_gr=$(gr mwd-web)
  [ -n "$mwdd_pw" ] && [ "${mwdd_pw%%:*}" = "${mwdd_pw#*:}" ] && [ "${mwdd_gr%%:*}" = "${mwdd_pw#*:}" ]
  check "systemd-sysusers --root: user mwdd and its group mwdd share one id (passwd $mwdd_pw, group ${mwdd_gr%%:*})" $?
  [ -n "$web_pw" ] && [ "${web_pw#*:}" = "${web_gr%%:*}" ] && [ "${web_pw%%:*}" != "${mwdd_pw%%:*}" ]
  check "... user mwd-web with its own group (passwd $web_pw, group ${web_gr%%:*})" $?
  [[ ",${mwdd_gr#*:}," == *,mwd-web,* ]]; check "... mwd-web is a member of the group mwdd (members: ${mwdd_gr#*:})" $?
  [ "$(awk -F: '$1 == "mwd-web" { print $7 }' "$sroot/etc/passwd")" = /usr/sbin/nologin ]
  check "... mwd-web cannot log in" $?
  up_pw=$(pw mwd-uplink); up_gr=$(gr mwd-uplink)
  [ -n "$up_pw" ] && [ "${up_pw#*:}" = "${up_gr%%:*}" ] && [ "${up_pw%%:*}" != "${mwdd_pw%%:*}" ] &&
    [ "${up_pw%%:*}" != "${web_pw%%:*}" ]
  check "... user mwd-uplink with its own group (passwd $up_pw, group ${up_gr%%:*})" $?
  [[ ",${mwdd_gr#*:}," == *,mwd-uplink,* ]]; check "... mwd-uplink is a member of the group mwdd (members: ${mwdd_gr#*:})" $?
  [ "$(awk -F: '$1 == "mwd-uplink" { print $7 }' "$sroot/etc/passwd")" = /usr/sbin/nologin ]
  check "... mwd-uplink cannot log in" $?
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
web=$root/lib/systemd/system/mwd-web.service
for l in 'Type=notify' 'User=mwd-web' 'Group=mwd-web' 'SupplementaryGroups=mwdd' \
         'ExecStartPre=/usr/bin/mwd-web --check-config --config /etc/mwd-web/mwd-web.toml' \
         'ExecStart=/usr/bin/mwd-web --config /etc/mwd-web/mwd-web.toml' \
         'LoadCredential=mwd-web-token:/etc/mwd-web/token' 'Restart=on-failure' 'ProtectSystem=strict' \
         'CapabilityBoundingSet=' 'IPAddressDeny=any' 'IPAddressAllow=localhost' 'WantedBy=multi-user.target'; do
  grep -qx "$l" "$web"; check "mwd-web.service: $l" $?
done
grep -Eq '^WatchdogSec=[1-9]' "$web"; check "mwd-web.service: WatchdogSec is set" $?
grep -Eq '^After=.*\bmwdd\.service\b' "$web"; check "mwd-web.service: After=mwdd.service" $?
grep -q '^DynamicUser' "$web"; [ $? -ne 0 ]; check "mwd-web.service: no DynamicUser (the static user is in the group mwdd)" $?
# mwd-web's packaged configuration: valid, the display socket mwdd's, loopback
# only, commands off (the token is then never needed by --check-config).
wconf=$root/etc/mwd-web/mwd-web.toml
"$root/usr/bin/mwd-web" --check-config --config "$wconf" >/dev/null; check "the packaged mwd-web --check-config accepts /etc/mwd-web/mwd-web.toml" $?
grep -q '^socket = "/run/mwdd/display.sock"' "$wconf"; check "mwd-web.toml: [display] socket is mwdd's" $?
grep -q '^bind = "127.0.0.1"' "$wconf"; check "mwd-web.toml: [web] bind is loopback" $?
sed -n '/^\[commands\]/,/^\[/p' "$wconf" | grep -Eq '^enabled = false'; check "mwd-web.toml: [commands] off" $?
# mwd-uplink.service: as hardened as mwd-web.service, with its own state
# directory and no watchdog (mwd-uplink sends none).
up=$root/lib/systemd/system/mwd-uplink.service
for l in 'Type=notify' 'User=mwd-uplink' 'Group=mwd-uplink' 'SupplementaryGroups=mwdd' \
         'ExecStartPre=/usr/bin/mwd-uplink --check-config --config /etc/mwd-uplink/mwd-uplink.toml' \
         'ExecStart=/usr/bin/mwd-uplink --config /etc/mwd-uplink/mwd-uplink.toml' \
         'LoadCredential=mwd-uplink-password:/etc/mwd-uplink/password' 'ConfigurationDirectory=mwd-uplink' \
         'StateDirectory=mwd-uplink' 'StateDirectoryMode=0750' 'UMask=0077' 'Restart=on-failure' \
         'ProtectSystem=strict' 'CapabilityBoundingSet=' 'NoNewPrivileges=yes' \
         'RestrictAddressFamilies=AF_UNIX AF_INET AF_INET6' 'IPAddressDeny=any' 'IPAddressAllow=localhost' \
         'WantedBy=multi-user.target'; do
  grep -qx "$l" "$up"; check "mwd-uplink.service: $l" $?
done
! grep -q '^WatchdogSec' "$up"; check "mwd-uplink.service: no WatchdogSec (mwd-uplink sends no watchdog pings)" $?
grep -Eq '^After=.*\bmwdd\.service\b' "$up"; check "mwd-uplink.service: After=mwdd.service" $?
grep -q '^DynamicUser' "$up"; [ $? -ne 0 ]; check "mwd-uplink.service: no DynamicUser (the static user is in the group mwdd)" $?
grep -q 'mwd-uplink --ip-allow' "$up"; check "mwd-uplink.service: its comments show the --ip-allow drop-in" $?
# mwd-uplink's packaged configuration: refused as shipped, because [site] rig
# and well must be set first (with the reason), accepted once they are; the
# display socket and the state directory are the package's.
uconf=$root/etc/mwd-uplink/mwd-uplink.toml
msg=$("$root/usr/bin/mwd-uplink" --check-config --config "$uconf" 2>&1); rc=$?
[ $rc -eq 1 ] && grep -Eq 'site\.rig: is required|\[site\] rig:? is required' <<<"$msg"
check "the packaged mwd-uplink --check-config refuses the shipped file (exit $rc: $msg)" $?
uset=$(mktemp)
sed -e 's/^#rig = /rig = /' -e 's/^#well = /well = /' "$uconf" >"$uset"
msg=$("$root/usr/bin/mwd-uplink" --check-config --config "$uset" 2>&1); rc=$?
[ $rc -eq 0 ]; check "... and accepts it with rig and well set (exit $rc: $msg)" $?
rm -f "$uset"
grep -q '^socket = "/run/mwdd/display.sock"' "$uconf"; check "mwd-uplink.toml: [display] socket is mwdd's" $?
grep -q '^directory = "/var/lib/mwd-uplink"' "$uconf"; check "mwd-uplink.toml: [state] directory is /var/lib/mwd-uplink (StateDirectory)" $?
grep -q '^host = "127.0.0.1"' "$uconf"; check "mwd-uplink.toml: [broker] host is loopback (what IPAddressAllow=localhost admits)" $?
grep -q 'latency_timer}="1"' "$root/lib/udev/rules.d/60-mwdd-serial.rules"; check "udev rule sets the FTDI latency_timer to 1 ms" $?
net=$root/usr/share/doc/mwdd/examples/80-mwdd-can.network
grep -qx 'BitRate=500K' "$net" && grep -qx 'RestartSec=100ms' "$net"; check "networkd example: BitRate=500K, RestartSec=100ms" $?

[ $fail -eq 0 ] && echo "package layout: all checks passed"
exit $fail
