#!/bin/bash
# Runs inside the vcan guest (via tests/drivers/can/vcan_run.sh): the driver
# polling mwd-sim as fast as it can, with candump on the same traffic; then
# a cangen flood into candump alone. Prints the counts for can_bench_report.
set -u
IF=${CAN_IF:?}; T=${MWD_TEST_TMP:?}; S=${BENCH_SECONDS:-5}
W=/dev/shm   # counts go to memory, not through hostfs
"$MWD_SIM" can --interface "$IF" --node 5 --heartbeat-ms 100 --noise-g 0 --noise-nt 0 & sim=$!
sleep 1
candump "$IF,185:7FF" > "$W/dump.txt" & dump=$!
sleep 0.5
"$CAN_PROBE" --interface "$IF" --node 5 --rate 10000 --seconds "$S" --quiet --status-ms 100000 > "$W/probe.txt"
kill "$dump" "$sim"; wait 2>/dev/null
final=$(grep '^final' "$W/probe.txt"); echo "$final"
frames=$(echo "$final" | tr ' ' '\n' | sed -n 's/^frames=//p')
polls=$(echo "$final" | tr ' ' '\n' | sed -n 's/^polls=//p')
# candump ran from 0.5 s before to just after the probe: trim by the probe's length, not its own
dumped=$(wc -l < "$W/dump.txt")
candump "$IF" > "$W/flood.txt" & dump=$!
sleep 0.5
start=$(date +%s.%N)
cangen "$IF" -g 0 -I 185 -L 7 -n 30000 -p 2 2>/dev/null
end=$(date +%s.%N)
sleep 0.3; kill "$dump"; wait 2>/dev/null
flood=$(wc -l < "$W/flood.txt")
echo "BENCH --driver-frames $frames --syncs $polls --candump-samples $dumped --seconds $S" \
     "--flood-frames $flood --flood-seconds $(echo "$end - $start" | bc -l 2>/dev/null || awk "BEGIN{print $end-$start}")"
