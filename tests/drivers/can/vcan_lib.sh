# Helpers for the vcan check scripts (sourced). CAN_IF is the interface.
set -u
T=${MWD_TEST_TMP:?}
IF=${CAN_IF:?}
FAILURES=0
BG_PIDS=()

fail() { echo "FAIL: $*"; FAILURES=$((FAILURES + 1)); }
pass() { echo "ok: $*"; }
expect() {  # expect "description" command...
  local what=$1; shift
  if "$@"; then pass "$what"; else fail "$what"; fi
}
# value NAME LINE: the number after NAME= in a counters line
value() { echo "$2" | tr ' ' '\n' | sed -n "s/^$1=//p"; }
# last_counters FILE: the probe's latest counters line
last_counters() { grep -E '^(counters|final) ' "$1" | tail -n 1; }
cleanup() {
  for p in "${BG_PIDS[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
}
trap cleanup EXIT
finish() {
  cleanup
  if [ "$FAILURES" -ne 0 ]; then echo "$FAILURES check(s) failed"; exit 1; fi
  echo "all checks passed"; exit 0
}
# hex_le V: an int16 as two little-endian hex bytes (what candump prints)
hex_le() { local u=$(( $1 < 0 ? $1 + 65536 : $1 )); printf '%02X%02X' $((u % 256)) $((u / 256)); }
