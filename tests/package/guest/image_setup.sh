#!/bin/bash
# Turns a tree made by mmdebstrap (Debian's packages only) into the root of the
# systemd guest that systemd_guest.sh boots in User-Mode Linux. Its text is part
# of the image cache key, so any change here rebuilds the image.
#     image_setup.sh TREE
set -euo pipefail
tree=${1:?usage: image_setup.sh TREE}
[ -x "$tree/lib/systemd/systemd" ] || { echo "image_setup.sh: $tree has no systemd" >&2; exit 1; }

echo mwdd-guest > "$tree/etc/hostname"
printf '127.0.0.1\tlocalhost\n127.0.1.1\tmwdd-guest\n::1\tlocalhost\n' > "$tree/etc/hosts"
printf '/dev/ubda\t/\text4\tdefaults\t0\t1\n' > "$tree/etc/fstab"
# A fresh machine id at every boot (the image itself has none).
: > "$tree/etc/machine-id"

# The journal stays in memory: the test reads it before the guest powers off.
mkdir -p "$tree/etc/systemd/journald.conf.d"
printf '[Journal]\nStorage=volatile\nRateLimitBurst=0\n' > "$tree/etc/systemd/journald.conf.d/mwdd-guest.conf"

# Nothing to log in on, no timers, no kernel modules (UML's kernel has what the
# test needs built in; the guest has no kmod): the guest runs one test and
# powers off. Every unit started at boot costs seconds in UML.
for unit in getty@tty1.service serial-getty@ttyS0.service console-getty.service \
            dpkg-db-backup.timer fstrim.timer e2scrub_all.timer e2scrub_reap.service \
            systemd-pstore.service systemd-tmpfiles-clean.timer modprobe@.service \
            systemd-update-utmp.service systemd-update-utmp-runlevel.service; do
  ln -sf /dev/null "$tree/etc/systemd/system/$unit"
done

# The entry point: mount the host directory named on the kernel command line
# (mwdd.share=PATH; hostfs, that directory only: the guest's root is its own
# ext4 image) and run the test script the host put there.
install -d "$tree/usr/local/sbin"
cat > "$tree/usr/local/sbin/mwdd-guest-entry" <<'ENTRY'
#!/bin/sh
share=$(sed -n 's/.*mwdd\.share=\([^ ]*\).*/\1/p' /proc/cmdline)
[ -n "$share" ] || { echo "mwdd-guest-entry: no mwdd.share= on the kernel command line"; exit 1; }
mkdir -p /mnt/share
mount -t hostfs -o "$share" none /mnt/share || exit 1
exec /bin/bash /mnt/share/guest_test.sh /mnt/share
ENTRY
chmod 0755 "$tree/usr/local/sbin/mwdd-guest-entry"

cat > "$tree/etc/systemd/system/mwdd-guest-test.service" <<'UNIT'
[Unit]
Description=mwdd systemd guest test (tests/package/guest)
ConditionKernelCommandLine=mwdd.share
After=multi-user.target
SuccessAction=poweroff-force
FailureAction=poweroff-force

[Service]
Type=oneshot
ExecStart=/usr/local/sbin/mwdd-guest-entry
StandardOutput=journal+console
StandardError=journal+console
TimeoutStartSec=infinity

[Install]
WantedBy=multi-user.target
UNIT
ln -sf /etc/systemd/system/mwdd-guest-test.service "$tree/etc/systemd/system/multi-user.target.wants/mwdd-guest-test.service"
