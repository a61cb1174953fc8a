// What a failed libmodbus read means for the link: which counter it goes to
// and whether the device itself is gone.
#pragma once

#include <cstdint>

namespace mwd::drivers::rtu {

enum class ReadFailure : std::uint8_t {
  timeout,    // no reply, or a reply that stopped part-way
  crc,        // a reply with a bad CRC
  exception,  // a well-formed Modbus exception reply
  bad_reply,  // wrong slave, function, length or exception code
  link_lost,  // the device failed (EIO, ENXIO, EBADF, hang-up, ...)
};

ReadFailure classify_read_errno(int err) noexcept;

}  // namespace mwd::drivers::rtu
