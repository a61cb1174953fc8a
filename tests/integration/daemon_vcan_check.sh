#!/bin/bash
# Run by tests/drivers/can/vcan_run.sh on a real vcan interface (CAN_IF),
# natively or inside User-Mode Linux: the daemon end-to-end test over CAN.
set -u
exec python3 "$MWD_E2E" --link can --can-if "$CAN_IF" --mwdd "$MWDD" --mwdctl "$MWDCTL" --mwd-sim "$MWD_SIM"
