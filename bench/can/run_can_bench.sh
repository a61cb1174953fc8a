#!/bin/bash
# CAN link throughput figures: bench/can/run_can_bench.sh [BUILD_DIR]
# (a plain, non-sanitized build with mwd-sim, can_link_probe and can_bench_report).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-$here/../../build/release}
export MWD_SIM=$build/tools/mwd-sim/mwd-sim CAN_PROBE=$build/tests/drivers/can/can_link_probe
export MWD_TEST_TMP=$build/bench/can/vcan_bench
report=$build/bench/can/can_bench_report
out=$(bash "$here/../../tests/drivers/can/vcan_run.sh" "$here/vcan_throughput.sh" 80)
echo "$out" | grep -v '^BENCH'
args=$(echo "$out" | sed -n 's/^BENCH //p')
[ -n "$args" ] || { echo "no measurements from the guest"; exit 1; }
# shellcheck disable=SC2086
"$report" $args
