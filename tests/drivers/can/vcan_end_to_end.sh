#!/bin/bash
# End to end on vcan: the SocketCAN link against mwd-sim, with candump and
# cansend as an independent peer in both directions.
. "$(dirname "$0")/vcan_lib.sh"
echo "== 1. link + mwd-sim, candump watching ($IF, $VCAN_MODE)"
candump -L "$IF" > "$T/dump.log" & BG_PIDS+=($!)
sleep 0.3
"$CAN_PROBE" --interface "$IF" --node 5 --seconds 3.5 --rate 20 --hb-timeout-ms 1000 > "$T/probe.log" &
probe=$!
sleep 0.3  # the link is listening before the tool boots, so it sees the boot-up
"$MWD_SIM" can --interface "$IF" --node 5 --heartbeat-ms 200 --seed 7 --truth-log "$T/truth.csv" --verbose \
  2> "$T/sim.err" & sim=$!
wait "$probe"
kill "$sim"; wait "$sim"
sleep 0.2
final=$(grep '^final' "$T/probe.log")
echo "$final"
expect "link opened" grep -q '^open ok' "$T/probe.log"
expect "state went connecting -> up" bash -c "grep '^state' '$T/probe.log' | awk '{print \$3}' | tr '\n' ' ' | grep -q 'connecting up'"
expect "final state up" test "$(value state "$final")" = up
frames=$(value frames "$final")
expect "at least 40 frames at 20 Hz (got $frames)" test "$frames" -ge 40
expect "no unpaired halves" test "$(value unpaired "$final")" = 0
expect "no bad frames" test "$(value bad "$final")" = 0
expect "heartbeats seen" test "$(value heartbeats "$final")" -ge 10
# Every decoded frame is a sample the model sent (counter and all six counts).
read -r matched unmatched truth_n < <(awk -F, '
  FNR == NR { if (FNR > 1) { key[$2 " " $3 " " $4 " " $5 " " $6 " " $7 " " $8] = 1; n++ } next }
  $1 == "frame" { k = $4 " " $5 " " $6 " " $7 " " $8 " " $9 " " $10; if (k in key) m++; else u++ }
  END { print m + 0, u + 0, n + 0 }' "$T/truth.csv" FS=' ' "$T/probe.log")
echo "frames matching the model: $matched, not matching: $unmatched, samples sent: $truth_n"
expect "every frame matches the model's counts" test "$unmatched" = 0
expect "every sample sent was received (but the last in flight)" test "$matched" -ge $((truth_n - 1))
expect "matched as many as delivered" test "$matched" = "$frames"
# What candump saw: the link's SYNC and NMT Start, the tool's boot-up, heartbeats and TPDOs.
polls=$(value polls "$final")
syncs=$(grep -c " 080#$" "$T/dump.log")
expect "candump saw the link's SYNCs ($syncs of $polls)" test "$syncs" -ge $((polls - 1))
expect "candump saw NMT Start for node 5 (000#0105)" grep -q ' 000#0105$' "$T/dump.log"
expect "candump saw the boot-up (705#00)" grep -q ' 705#00$' "$T/dump.log"
expect "candump saw pre-operational heartbeats (705#7F)" grep -q ' 705#7F$' "$T/dump.log"
expect "candump saw operational heartbeats (705#05)" grep -q ' 705#05$' "$T/dump.log"
bytes_ok=0
while IFS=, read -r _ c gx gy gz hx hy hz _; do
  cc=$(printf '%02X' "$c")
  grep -q " 185#$(hex_le "$gx")$(hex_le "$gy")$(hex_le "$gz")$cc$" "$T/dump.log" &&
    grep -q " 285#$(hex_le "$hx")$(hex_le "$hy")$(hex_le "$hz")$cc$" "$T/dump.log" && bytes_ok=$((bytes_ok + 1))
done < <(sed -n '2,11p' "$T/truth.csv")
expect "candump saw the model's first 10 samples byte for byte ($bytes_ok)" test "$bytes_ok" = 10
kill "${BG_PIDS[0]}" 2>/dev/null

echo "== 1b. NMT from cansend: stop, then reset node (the link restarts it after the boot-up)"
candump -L "$IF" > "$T/dump1b.log" & BG_PIDS+=($!)
"$CAN_PROBE" --interface "$IF" --node 5 --seconds 300 --rate 20 --hb-timeout-ms 1000 --quiet > "$T/nmt.log" &
probe=$!; BG_PIDS+=($probe)
"$MWD_SIM" can --interface "$IF" --node 5 --heartbeat-ms 200 --truth-log "$T/truth_nmt.csv" 2>> "$T/sim.err" &
sim=$!; BG_PIDS+=($sim)
sleep 1.5
a=$(last_counters "$T/nmt.log"); echo "running: $a"
expect "up before NMT stop" test "$(value state "$a")" = up
cansend "$IF" 000#0205
sleep 0.6
b=$(last_counters "$T/nmt.log")
sleep 1
c=$(last_counters "$T/nmt.log"); echo "stopped: $c"
expect "no samples while stopped ($(( $(value frames "$c") - $(value frames "$b") )))" \
  test "$(value frames "$c")" = "$(value frames "$b")"
expect "the link is not up while the tool is stopped" test "$(value state "$c")" != up
expect "candump saw the stopped heartbeat (705#04)" grep -q ' 705#04$' "$T/dump1b.log"
cansend "$IF" 000#8105
sleep 1.5
d=$(last_counters "$T/nmt.log"); echo "after reset: $d"
expect "up again after reset node" test "$(value state "$d")" = up
expect "samples resume ($(( $(value frames "$d") - $(value frames "$c") )))" \
  test $(( $(value frames "$d") - $(value frames "$c") )) -ge 10
expect "the reset tool booted again (two boot-ups)" test "$(grep -c ' 705#00$' "$T/dump1b.log")" = 2
expect "and was started twice by the link" test "$(grep -c ' 000#0105$' "$T/dump1b.log")" -ge 2
expect "its sample counter restarted at 0" test "$(cut -d, -f2 "$T/truth_nmt.csv" | grep -cx 0)" = 2
kill "$probe" "$sim" "${BG_PIDS[@]}" 2>/dev/null; wait 2>/dev/null

echo "== 2. cansend injects a hand-built TPDO pair; NMT Start switched off"
candump -L "$IF" > "$T/dump2.log" & BG_PIDS+=($!)
"$CAN_PROBE" --interface "$IF" --node 5 --seconds 3.5 --rate 10 --no-nmt --pair-timeout-ms 1500 > "$T/inject.log" &
probe=$!
sleep 0.6
cansend "$IF" 705#7F               # pre-operational: with --no-nmt the link must not start it
cansend "$IF" 185#E80318FC00402A   # Gx 1000, Gy -1000, Gz 16384, counter 42
cansend "$IF" 285#39300000C7CF2A   # Hx 12345, Hy 0, Hz -12345, counter 42
cansend "$IF" 185#01000200030007   # counter 7: its TPDO2 never comes
cansend "$IF" 285#010203           # wrong length
wait "$probe"
final=$(grep '^final' "$T/inject.log")
echo "$final"
expect "the injected pair decodes to the hand-built values" \
  grep -Eq '^frame [0-9.]+ 1 42 1000 -1000 16384 12345 0 -12345$' "$T/inject.log"
expect "one frame" test "$(value frames "$final")" = 1
expect "one unpaired half dropped" test "$(value unpaired "$final")" = 1
expect "one bad frame" test "$(value bad "$final")" = 1
expect "one heartbeat" test "$(value heartbeats "$final")" = 1
expect "no NMT sent with send_nmt_start off" test "$(grep -c ' 000#' "$T/dump2.log")" = 0
expect "SYNCs still sent" grep -q ' 080#$' "$T/dump2.log"

echo "== 3. CAN FD: one frame with all six values"
mtu=$(cat "/sys/class/net/$IF/mtu")
if [ "$mtu" = 72 ]; then
  candump -L "$IF" > "$T/dump3.log" & BG_PIDS+=($!)
  "$CAN_PROBE" --interface "$IF" --node 5 --seconds 2 --rate 20 --fd > "$T/fd.log" &
  probe=$!
  sleep 0.2
  "$MWD_SIM" can --interface "$IF" --node 5 --fd --heartbeat-ms 200 --seed 3 --truth-log "$T/truth_fd.csv" & sim=$!
  wait "$probe"; kill "$sim"; wait "$sim"
  final=$(grep '^final' "$T/fd.log")
  echo "$final"
  expect "FD frames delivered" test "$(value frames "$final")" -ge 15
  read -r m u < <(awk -F, 'FNR == NR { if (FNR > 1) key[$2 " " $3 " " $4 " " $5 " " $6 " " $7 " " $8] = 1; next }
    $1 == "frame" { k = $4 " " $5 " " $6 " " $7 " " $8 " " $9 " " $10; if (k in key) m++; else u++ }
    END { print m + 0, u + 0 }' "$T/truth_fd.csv" FS=' ' "$T/fd.log")
  expect "FD frames match the model ($m matched, $u not)" test "$u" = 0 -a "$m" -ge 15
  expect "candump saw 16-byte FD frames on 0x185" grep -Eq ' 185##[0-9A-F][0-9A-F]{32}$' "$T/dump3.log"
else
  fail "vcan MTU is $mtu, not 72: cannot test CAN FD"
fi
finish
