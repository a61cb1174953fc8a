#include "drivers/modbus/rtu_error_class.hpp"

#include <modbus/modbus.h>

#include <cerrno>

namespace mwd::drivers::rtu {

ReadFailure classify_read_errno(int err) noexcept {
  if (err == ETIMEDOUT) return ReadFailure::timeout;
  if (err == EMBBADCRC) return ReadFailure::crc;
  if (err >= EMBXILFUN && err <= EMBXGTAR) return ReadFailure::exception;
  if (err == EMBBADDATA || err == EMBBADEXC || err == EMBUNKEXC || err == EMBMDATA || err == EMBBADSLAVE)
    return ReadFailure::bad_reply;
  // EINTR: a signal cut the wait short; the next poll simply tries again.
  if (err == EINTR) return ReadFailure::timeout;
  return ReadFailure::link_lost;
}

}  // namespace mwd::drivers::rtu
