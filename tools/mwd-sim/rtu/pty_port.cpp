#include "tools/mwd-sim/rtu/pty_port.hpp"

#include <fcntl.h>
#include <stdlib.h>
#include <sys/select.h>
#include <termios.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <system_error>

namespace mwd::sim {

namespace {
[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}
}  // namespace

void PtyPort::open() {
  close();
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  if (master < 0) throw_errno("posix_openpt");
  std::array<char, 128> name{};
  if (grantpt(master) != 0 || unlockpt(master) != 0 || ptsname_r(master, name.data(), name.size()) != 0) {
    const int err = errno;
    ::close(master);
    errno = err;
    throw_errno("preparing the pty");
  }
  const int slave = ::open(name.data(), O_RDWR | O_NOCTTY);
  if (slave < 0) {
    const int err = errno;
    ::close(master);
    errno = err;
    throw_errno(std::string("opening ") + name.data());
  }
  // Raw from the start: a client that does not set termios itself must not
  // see its requests echoed back or its bytes translated.
  termios tio{};
  tcgetattr(slave, &tio);
  cfmakeraw(&tio);
  tcsetattr(slave, TCSANOW, &tio);
  if (master >= FD_SETSIZE) {  // libmodbus waits on it with select()
    ::close(slave);
    ::close(master);
    errno = EMFILE;
    throw_errno("pty descriptor beyond FD_SETSIZE");
  }
  master_ = master;
  slave_hold_ = slave;
  slave_path_ = name.data();

  // Replace the link atomically, so a client never finds it missing mid-update.
  const std::string tmp = link_ + ".tmp" + std::to_string(getpid());
  ::unlink(tmp.c_str());
  if (::symlink(slave_path_.c_str(), tmp.c_str()) != 0 || ::rename(tmp.c_str(), link_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    close();
    errno = err;
    throw_errno("linking " + link_);
  }
}

void PtyPort::close() noexcept {
  if (master_ < 0) return;
  ::unlink(link_.c_str());
  ::close(slave_hold_);
  ::close(master_);
  slave_hold_ = master_ = -1;
}

}  // namespace mwd::sim
