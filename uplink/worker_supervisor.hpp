// Runs mwd-uplink's work in a child process and starts it again if it dies
// of a signal. The MQTT client library parses what a possibly hostile broker
// sends, and Debian's libmosquitto 2.0.11 aborts (an assertion) on some
// malformed MQTT 5 packets: the service must outlive that. The cursor is on
// disk, so a new worker resumes where the broker's acknowledgements left off.
// The child dies with its parent (PR_SET_PDEATHSIG), so a SIGKILL of the
// service never leaves a second publisher behind.
#pragma once

#include <functional>

namespace mwd::uplink {

// Returns 0 once the worker has stopped after SIGTERM or SIGINT (passed on
// to it), 1 when it cannot be started. A worker that ends otherwise (killed
// by a signal, or exiting on its own) is logged and started again after a
// delay doubling from min_delay_s to max_delay_s (from the minimum again
// after a worker that ran a minute or more). Sends READY=1 to systemd.
int run_supervised(const std::function<int()>& work, double min_delay_s, double max_delay_s);

}  // namespace mwd::uplink
