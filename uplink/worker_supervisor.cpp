#include "uplink/worker_supervisor.hpp"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <systemd/sd-daemon.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <string>

#include "daemon/base/log.hpp"
#include "drivers/clock.hpp"
#include "text/errno_text.hpp"

namespace mwd::uplink {

namespace log = daemon::log;

namespace {

constexpr double kHealthyRunS = 60.0;

}  // namespace

int run_supervised(const std::function<int()>& work, double min_delay_s, double max_delay_s) {
  sigset_t watched, old;
  sigemptyset(&watched);
  sigaddset(&watched, SIGTERM);
  sigaddset(&watched, SIGINT);
  sigaddset(&watched, SIGCHLD);
  ::sigprocmask(SIG_BLOCK, &watched, &old);
  const pid_t parent = ::getpid();
  double delay = min_delay_s;
  for (;;) {
    const double started = monotonic_s();
    const pid_t child = ::fork();
    if (child < 0) {
      log::error(std::string("cannot start the worker: fork: ") + text::errno_text(errno));
      return 1;
    }
    if (child == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(1);  // the parent died before prctl
      ::sigprocmask(SIG_SETMASK, &old, nullptr);
      ::_exit(work());
    }
    // The service is up once its worker runs (the worker's STATUS= needs
    // NotifyAccess=all in the unit).
    sd_notify(0, "READY=1");
    // Wait for the worker, passing a stop request on.
    int status = 0;
    bool stopping = false;
    for (;;) {
      siginfo_t info{};
      const int sig = ::sigwaitinfo(&watched, &info);
      if (sig < 0) continue;  // EINTR
      if (sig == SIGTERM || sig == SIGINT) {
        stopping = true;
        ::kill(child, sig);
        continue;
      }
      const pid_t done = ::waitpid(child, &status, WNOHANG);
      if (done == child) break;
    }
    if (stopping) return 0;
    // Any end that was not asked for is a fault: start the worker again.
    if (monotonic_s() - started >= kHealthyRunS) delay = min_delay_s;
    char line[320];
    if (WIFEXITED(status)) {
      std::snprintf(line, sizeof line,
                    "the worker exited with status %d; starting it again in %.1f s (the cursor is on disk: "
                    "nothing acknowledged is lost, nothing unacknowledged is skipped)",
                    WEXITSTATUS(status), delay);
    } else {
      const int sig = WTERMSIG(status);
      std::snprintf(
          line, sizeof line,
          "the worker died of signal %d (%s)%s; starting it again in %.1f s (the cursor is on disk: "
          "nothing acknowledged is lost, nothing unacknowledged is skipped)",
          sig, ::strsignal(sig),
          sig == SIGABRT ? ", most likely the MQTT library's assertion on a malformed packet from the broker" : "",
          delay);
    }
    log::error(line);
    // Wait out the delay, but stop at once when asked to.
    const double until = monotonic_s() + delay;
    for (;;) {
      timespec left = timespec_of_seconds(until - monotonic_s());
      siginfo_t info{};
      const int s = ::sigtimedwait(&watched, &info, &left);
      if (s == SIGTERM || s == SIGINT) return 0;
      if (s < 0 && errno == EAGAIN) break;
    }
    delay = std::min(max_delay_s, delay * 2.0);
  }
}

}  // namespace mwd::uplink
