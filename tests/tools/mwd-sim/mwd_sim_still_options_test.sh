#!/usr/bin/env bash
# mwd-sim's still-period options as a user gives them: help text, the "well"
# scenario, --still-seconds, and the reasons for refusing bad values.
# Needs MWD_SIM (the binary).
source "$(dirname "$0")/../../support/cli_checks.sh"

expect_exit "help" 0 "$MWD_SIM" --help
grep -q -- "--still-seconds S" "$tmp/out"; check "help names --still-seconds" $?
grep -q "multi-station, well" "$tmp/out"; check "help lists the well scenario" $?

# Runs: a pty slave nobody polls, for half a second.
expect_exit "well scenario runs" 0 "$MWD_SIM" rtu --pty "$tmp/link1" --scenario well --duration 0.5
expect_exit "multi-station with still seconds runs" 0 \
  "$MWD_SIM" rtu --pty "$tmp/link2" --scenario multi-station --still-seconds 10 --duration 0.5
expect_exit "still seconds 0 on a held station runs" 0 \
  "$MWD_SIM" rtu --pty "$tmp/link3" --scenario demo --still-seconds 0 --duration 0.5

# Refusals, before any link is opened.
expect_exit "negative still seconds" 2 "$MWD_SIM" rtu --pty "$tmp/x" --scenario well --still-seconds -1
grep -q -- "--still-seconds must be >= 0" "$tmp/err"; check "negative: reason" $?
expect_exit "not a number" 2 "$MWD_SIM" rtu --pty "$tmp/x" --still-seconds soon
expect_exit "still longer than a station" 2 \
  "$MWD_SIM" rtu --pty "$tmp/x" --scenario multi-station --still-seconds 31
grep -q "must not exceed the time at each station" "$tmp/err"; check "too long: reason" $?
expect_exit "still on a station held forever" 2 "$MWD_SIM" rtu --pty "$tmp/x" --scenario demo --still-seconds 5
grep -q "no station has an end" "$tmp/err"; check "held forever: reason" $?
expect_exit "well with stations shorter than its still time" 2 \
  "$MWD_SIM" rtu --pty "$tmp/x" --scenario well --station-seconds 10
grep -q "still time must not exceed its duration" "$tmp/err"; check "well too short: reason" $?
expect_exit "unknown scenario" 2 "$MWD_SIM" rtu --pty "$tmp/x" --scenario nosuch
grep -q "multi-station, well" "$tmp/err"; check "unknown scenario lists well" $?

exit $fail
