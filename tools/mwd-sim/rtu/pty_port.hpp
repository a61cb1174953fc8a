// A pseudo-terminal that stands in for the tool's serial port: mwd-sim holds
// the master, a master (the driver, pymodbus, mbpoll) opens the slave side.
// A stable symlink LINK -> /dev/pts/N is kept, so that after close() and
// open() — the fault "port vanished and came back" — the new pty is found
// at the same name, as udev's by-id names do for a USB adapter.
#pragma once

#include <string>

namespace mwd::sim {

class PtyPort {
 public:
  explicit PtyPort(std::string link_path) : link_(std::move(link_path)) {}
  ~PtyPort() { close(); }
  PtyPort(const PtyPort&) = delete;
  PtyPort& operator=(const PtyPort&) = delete;

  // Creates a new pty and points the link at it. Throws std::system_error.
  void open();
  // Closes the pty (a reader of the slave then gets EIO) and removes the link.
  void close() noexcept;

  bool is_open() const noexcept { return master_ >= 0; }
  int master_fd() const noexcept { return master_; }
  const std::string& slave_path() const noexcept { return slave_path_; }
  const std::string& link_path() const noexcept { return link_; }

 private:
  std::string link_;
  std::string slave_path_;
  int master_ = -1;
  // mwd-sim keeps the slave open too: without any slave open, the master
  // reads EIO and polls as hung up between two clients.
  int slave_hold_ = -1;
};

}  // namespace mwd::sim
