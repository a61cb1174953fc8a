#!/bin/bash
# Faults on vcan, all in one run of the link (no restart): the tool stops
# and comes back, TPDO2 never comes, random and wrong-length frames, the
# interface is deleted and re-added, a bus-off error frame. After each, the
# link recovers and its counters say what happened.
. "$(dirname "$0")/vcan_lib.sh"
P=$T/probe.log
SIM_ARGS=(can --interface "$IF" --node 5 --heartbeat-ms 200 --verbose)
start_sim() { "$MWD_SIM" "${SIM_ARGS[@]}" "$@" 2>> "$T/sim.err" & SIM=$!; BG_PIDS+=($SIM); }
snap() { sleep 0.3; last_counters "$P"; }  # let a counters line (every 250 ms) catch up
delta() { echo $(( $(value "$1" "$3") - $(value "$1" "$2") )); }

echo "== faults on $IF ($VCAN_MODE)"
"$CAN_PROBE" --interface "$IF" --node 5 --seconds 300 --rate 20 --hb-timeout-ms 800 --pair-timeout-ms 100 \
  --quiet > "$P" & probe=$!; BG_PIDS+=($probe)
start_sim
sleep 2.5
s0=$(snap); echo "running:        $s0"
expect "frames flowing before the faults" test "$(value frames "$s0")" -ge 20
expect "state up before the faults" test "$(value state "$s0")" = up

echo "-- the tool stops (process killed) and restarts"
kill "$SIM"; wait "$SIM" 2>/dev/null
sleep 1.6
s1=$(snap); echo "tool stopped:   $s1"
expect "tool-offline after the heartbeat timeout" test "$(value state "$s1")" = tool-offline
expect "heartbeat timeout counted" test "$(value timeouts "$s1")" -ge 1
start_sim
sleep 1.5
s2=$(snap); echo "tool back:      $s2"
expect "up again after the tool restarts" test "$(value state "$s2")" = up
expect "frames resume ($(delta frames "$s1" "$s2"))" test "$(delta frames "$s1" "$s2")" -ge 10

echo "-- TPDO2 never comes"
kill "$SIM"; wait "$SIM" 2>/dev/null
b3=$(snap)  # baseline once the previous tool has stopped
start_sim --no-tpdo2
sleep 2
s3=$(snap); echo "no TPDO2:       $s3"
expect "no frames without TPDO2 ($(delta frames "$b3" "$s3"))" test "$(delta frames "$b3" "$s3")" = 0
expect "unpaired TPDO1 halves counted ($(delta unpaired "$b3" "$s3"))" test "$(delta unpaired "$b3" "$s3")" -ge 15
expect "not up while no sample completes" test "$(value state "$s3")" != up
expect "heartbeats still counted" test "$(delta heartbeats "$b3" "$s3")" -ge 5
kill "$SIM"; wait "$SIM" 2>/dev/null
b4=$(snap)
start_sim --drop-tpdo2-every 3
sleep 2
s4=$(snap); echo "TPDO2 1 in 3 lost: $s4"
df=$(delta frames "$b4" "$s4"); du=$(delta unpaired "$b4" "$s4")
expect "frames resume with every 3rd TPDO2 lost ($df frames, $du unpaired)" test "$df" -ge 15 -a "$du" -ge 5
# Two of every three samples complete: unpaired should be about half the frames.
expect "about one in three unpaired" test $((du * 4)) -ge "$df" -a $((du * 3)) -le $((df * 2))
expect "up again" test "$(value state "$s4")" = up

echo "-- random and wrong-length frames (cangen)"
cangen "$IF" -I 185 -L 3 -n 50 -g 2     # TPDO1 id, 3 bytes
cangen "$IF" -I 285 -L 8 -n 50 -g 2     # TPDO2 id, 8 bytes
cangen "$IF" -I 705 -L 1 -D 42 -n 20 -g 2  # heartbeat id, state 0x42 (no NMT state)
cangen "$IF" -n 300 -g 1                # random ids, lengths and data
sleep 0.5
s5=$(snap); echo "after cangen:   $s5"
expect "wrong-length frames counted as bad ($(delta bad "$s4" "$s5"))" test "$(delta bad "$s4" "$s5")" -ge 120
expect "still up during the junk" test "$(value state "$s5")" = up
expect "frames kept coming ($(delta frames "$s4" "$s5"))" test "$(delta frames "$s4" "$s5")" -ge 10

echo "-- the interface is deleted and re-added"
ip link del "$IF"
sleep 1.5
s6=$(snap); echo "deleted:        $s6"
expect "link down while the interface is gone" test "$(value state "$s6")" = down
ip link add dev "$IF" type vcan && ip link set up "$IF"
sleep 3
s7=$(snap); echo "re-added:       $s7"
expect "reconnected ($(value reconnects "$s7"))" test "$(value reconnects "$s7")" -ge 1
expect "up again after re-adding" test "$(value state "$s7")" = up
expect "frames resume after re-adding ($(delta frames "$s6" "$s7"))" test "$(delta frames "$s6" "$s7")" -ge 10
expect "mwd-sim survived the interface loss" kill -0 "$SIM"
expect "the sim reopened the interface" grep -q "is back" "$T/sim.err"
grep '^state' "$P" | grep -q ' down error=' && pass "down state reported with a reason" || fail "no down state line"

echo "-- the reader stalls: the kernel drops what its socket queue cannot hold"
b9=$(snap)
kill -STOP "$probe"
cangen "$IF" -I 185 -L 2 -n 4000 -g 0 -p 5 2>/dev/null  # admitted by the filter, wrong length
kill -CONT "$probe"
sleep 1.5
s9=$(snap); echo "after the stall: $s9"
dk=$(delta kernel_drops "$b9" "$s9"); db=$(delta bad "$b9" "$s9")
expect "kernel drops counted (SO_RXQ_OVFL: $dk)" test "$dk" -gt 0
expect "every flooded frame is either decoded as bad or a kernel drop ($db + $dk of 4000, plus any heartbeats dropped with them)" \
  test $((db + dk)) -ge 3990 -a $((db + dk)) -le 4030
expect "up again after the stall" test "$(value state "$s9")" = up

echo "-- a bus-off error frame"
cansend "$IF" 20000040#0000000000000000   # CAN_ERR_FLAG | CAN_ERR_BUSOFF
cansend "$IF" 20000004#0010000000000000   # controller: rx error-passive
sleep 0.5
s8=$(snap); echo "error frames:   $s8"
expect "error frames counted in bus_errors ($(delta bus_errors "$s9" "$s8"))" test "$(delta bus_errors "$s9" "$s8")" = 2
expect "frames still flow after the error frames" test "$(delta frames "$s9" "$s8")" -ge 5
kill -INT "$probe"; wait "$probe"
echo "$(grep '^final' "$P")"
grep '^last_error' "$P"
grep '^state' "$P"
expect "the link's last error names the controller problem" grep -q '^last_error CAN controller: .*error-passive' "$P"
finish
