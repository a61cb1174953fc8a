#include "drivers/modbus/rtu_register_map.hpp"

namespace mwd::drivers::rtu {

const char* to_string(DecodeStatus s) noexcept {
  switch (s) {
    case DecodeStatus::ok: return "ok";
    case DecodeStatus::too_few_registers: return "too few registers (the axes need 6)";
    case DecodeStatus::too_many_registers: return "too many registers (the map has 9)";
  }
  return "unknown";
}

namespace {
// Registers carry int16 counts as their two's-complement bit pattern.
std::int16_t as_signed(std::uint16_t v) noexcept { return static_cast<std::int16_t>(v); }
std::uint16_t as_unsigned(std::int16_t v) noexcept { return static_cast<std::uint16_t>(v); }
}  // namespace

DecodeStatus decode_registers(std::span<const std::uint16_t> regs, RawFrame& out) noexcept {
  if (regs.size() < static_cast<std::size_t>(kAxisRegisters)) return DecodeStatus::too_few_registers;
  if (regs.size() > static_cast<std::size_t>(kMapRegisters)) return DecodeStatus::too_many_registers;
  for (std::size_t i = 0; i < 3; ++i) {
    out.g[i] = as_signed(regs[i]);
    out.h[i] = as_signed(regs[3 + i]);
  }
  // RawFrame keeps the counter's low byte, enough to see gaps and repeats.
  out.counter = regs.size() > kCounterRegister ? static_cast<std::uint8_t>(regs[kCounterRegister] & 0xFFu) : 0;
  out.status = regs.size() > kStatusRegister ? regs[kStatusRegister] : 0;
  out.temperature = regs.size() > kTemperatureRegister ? as_signed(regs[kTemperatureRegister]) : kNoTemperature;
  return DecodeStatus::ok;
}

std::array<std::uint16_t, kMapRegisters> encode_registers(const ToolRegisters& r) noexcept {
  std::array<std::uint16_t, kMapRegisters> regs{};
  for (std::size_t i = 0; i < 3; ++i) {
    regs[i] = as_unsigned(r.g[i]);
    regs[3 + i] = as_unsigned(r.h[i]);
  }
  regs[kCounterRegister] = r.counter;
  regs[kStatusRegister] = r.status;
  regs[kTemperatureRegister] = as_unsigned(r.temperature);
  return regs;
}

}  // namespace mwd::drivers::rtu
