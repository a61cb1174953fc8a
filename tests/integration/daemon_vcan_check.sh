#!/bin/bash
# Run by tests/drivers/can/vcan_run.sh on a real vcan interface (CAN_IF),
# natively or inside User-Mode Linux: the daemon end-to-end test over CAN,
# then the tool's temperature over CAN, then a recorded live run over CAN
# replayed against the daemon's lines.
set -u
python3 "$MWD_E2E" --link can --can-if "$CAN_IF" --mwdd "$MWDD" --mwdctl "$MWDCTL" --mwd-sim "$MWD_SIM" || exit 1
python3 "$(dirname "$MWD_E2E")/can_temperature_test.py" --can-if "$CAN_IF" --mwdd "$MWDD" --mwd-sim "$MWD_SIM" || exit 1
exec python3 "$(dirname "$MWD_E2E")/daemon_replay_test.py" --link can --can-if "$CAN_IF" --mwdd "$MWDD" \
  --mwdctl "$MWDCTL" --mwd-sim "$MWD_SIM"
