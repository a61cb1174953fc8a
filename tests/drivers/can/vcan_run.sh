#!/bin/bash
# Runs one vcan check script (argument 1) on a real vcan interface: natively
# when this kernel can create one, otherwise inside User-Mode Linux booted
# on the host's root filesystem. The check's exit status is the test's; if
# neither way to get a vcan works, the test fails and says why. One case is
# reported as skipped (exit 77) instead: a host CPU whose register state
# Debian 12's User-Mode Linux (6.1) cannot handle (AVX-512/AMX hosts: the
# guest dies with "ptrace set fp regs failed" before its first process runs).
#
# Needs MWD_SIM, CAN_PROBE (binaries) and MWD_TEST_TMP (a scratch directory).
# MWD_GUEST_ENV ("NAME=value ...", no spaces in values) is exported in the guest too.
set -u
check=${1:?usage: vcan_run.sh CHECK_SCRIPT [GUEST_TIMEOUT_S]}
guest_timeout=${2:-85}
: "${MWD_SIM:?}" "${CAN_PROBE:?}" "${MWD_TEST_TMP:?}"
# The guest's init runs from /, so every path it is given must be absolute.
MWD_TEST_TMP=$(realpath -m "$MWD_TEST_TMP")
MWD_SIM=$(realpath "$MWD_SIM") && CAN_PROBE=$(realpath "$CAN_PROBE") && check=$(realpath "$check") || {
  echo "FAIL: a binary or the check script is missing"; exit 1; }
export MWD_TEST_TMP MWD_SIM CAN_PROBE
rm -rf "$MWD_TEST_TMP" && mkdir -p "$MWD_TEST_TMP"
for tool in cansend candump cangen ip; do
  command -v "$tool" >/dev/null || { echo "FAIL: $tool not found (install can-utils, iproute2)"; exit 1; }
done

# Native: a kernel with CAN (a surface unit's Debian kernel).
native_if=mwdvcan0
if ip link add dev "$native_if" type vcan 2>/dev/null; then
  ip link set up "$native_if"
  echo "vcan: native ($native_if)"
  CAN_IF=$native_if VCAN_MODE=native bash "$check"
  rc=$?
  ip link del "$native_if" 2>/dev/null
  exit $rc
fi

# Otherwise: User-Mode Linux, which ships the CAN modules.
uml=$(command -v linux.uml || true)
moddir=$(ls -d /usr/lib/uml/modules/*/kernel 2>/dev/null | head -n1)
if [ -z "$uml" ] || [ -z "$moddir" ]; then
  echo "FAIL: this kernel cannot create a vcan interface and User-Mode Linux is not installed"
  echo "      (apt-get install user-mode-linux kmod; see /work/shared/notes/vcan-without-kernel-can.md)"
  exit 1
fi
command -v insmod >/dev/null || { echo "FAIL: insmod not found (apt-get install kmod)"; exit 1; }

result=$MWD_TEST_TMP/guest_rc
guest_log=$MWD_TEST_TMP/guest.log
init=$MWD_TEST_TMP/guest_init.sh
cat > "$init" <<GUEST
#!/bin/sh
# PID 1 of the guest: load CAN, create vcan0, run the check, report, halt.
: > "$MWD_TEST_TMP/guest_started"
export PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sys /sys
# The host's /dev is not part of the hostfs view: give the guest its own.
mount -t devtmpfs devtmpfs /dev 2>/dev/null || mount -t tmpfs tmpfs /dev
[ -e /dev/null ] || mknod -m 666 /dev/null c 1 3
[ -e /dev/fd ] || ln -s /proc/self/fd /dev/fd
mkdir -p /dev/shm && mount -t tmpfs tmpfs /dev/shm
report() { echo "\$1" > "$result"; halt -f; }
for m in net/can/can.ko net/can/can-raw.ko drivers/net/can/dev/can-dev.ko drivers/net/can/vcan.ko; do
  insmod "$moddir/\$m" || { echo "guest: insmod \$m failed" > "$guest_log"; report 97; }
done
ip link set up lo
ip link add dev vcan0 type vcan && ip link set up vcan0 || { echo "guest: cannot create vcan0" > "$guest_log"; report 98; }
export MWD_SIM="$MWD_SIM" CAN_PROBE="$CAN_PROBE" MWD_TEST_TMP="$MWD_TEST_TMP" CAN_IF=vcan0 VCAN_MODE=uml
export BENCH_SECONDS="${BENCH_SECONDS:-5}"
${MWD_GUEST_ENV:+export $MWD_GUEST_ENV}
cd "$MWD_TEST_TMP"
bash "$check" > "$guest_log" 2>&1
report \$?
GUEST
chmod +x "$init"
echo "vcan: User-Mode Linux ($uml, modules $moddir)"
timeout "$guest_timeout" "$uml" mem=384M rootfstype=hostfs rootflags=/ rw init="$init" con=null con0=null,fd:1 \
  > "$MWD_TEST_TMP/uml_console.log" 2>&1
uml_rc=$?
[ -f "$guest_log" ] && cat "$guest_log"
if [ ! -f "$MWD_TEST_TMP/guest_started" ] && grep -q "ptrace set fp regs failed" "$MWD_TEST_TMP/uml_console.log"; then
  echo "SKIPPED: User-Mode Linux cannot start a process on this host CPU (its kernel 6.1 fails"
  echo "         'ptrace set fp regs' on hosts with a large AVX-512/AMX register state), and this"
  echo "         kernel has no CAN: no vcan can be made here. The check did not run."
  grep -m1 "ptrace set fp regs failed" "$MWD_TEST_TMP/uml_console.log"
  exit 77
fi
if [ ! -f "$result" ]; then
  echo "FAIL: the UML guest did not report a result (linux.uml exit $uml_rc); console:"
  tail -n 30 "$MWD_TEST_TMP/uml_console.log"
  exit 1
fi
rc=$(cat "$result")
echo "vcan: guest check exit status $rc"
[ "$rc" = 0 ]
