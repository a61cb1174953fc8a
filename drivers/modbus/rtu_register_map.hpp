// The tool's Modbus register map (docs/wire-modbus-rtu.md): registers
// 0..5 = Gx, Gy, Gz, Hx, Hy, Hz as int16 counts, 6 = sample counter,
// 7 = status word, 8 = the tool's temperature (int16, 0.01 degC, 0x8000 =
// no reading; read only with register_count 9). Decoding into a RawFrame and encoding (for mwd-sim) are
// pure and allocation-free; the link adds the receive times and seq.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "core/crc16.hpp"  // every frame's CRC (mwd::crc16)
#include "drivers/tool_link.hpp"

namespace mwd::drivers::rtu {

constexpr int kAxisRegisters = 6;  // the minimum a read must cover
constexpr int kCounterRegister = 6;
constexpr int kStatusRegister = 7;
constexpr int kTemperatureRegister = 8;
constexpr int kMapRegisters = 9;  // the whole map

// Status word bits (the rest are reserved and sent as 0).
constexpr std::uint16_t kStatusSaturated = 0x0001;  // a value was clipped to int16

enum class DecodeStatus : std::uint8_t { ok, too_few_registers, too_many_registers };
const char* to_string(DecodeStatus s) noexcept;

// regs holds the registers read from the map's start, 6 to 9 of them; with 6
// the counter and status are 0, with 7 the status is 0, with fewer than 9 the
// temperature is kNoTemperature. Only g, h, counter, status and temperature
// of out are written.
DecodeStatus decode_registers(std::span<const std::uint16_t> regs, RawFrame& out) noexcept;

struct ToolRegisters {
  std::array<std::int16_t, 3> g{};
  std::array<std::int16_t, 3> h{};
  std::uint16_t counter = 0;
  std::uint16_t status = 0;
  std::int16_t temperature = kNoTemperature;  // 0.01 degC
};
std::array<std::uint16_t, kMapRegisters> encode_registers(const ToolRegisters& r) noexcept;

}  // namespace mwd::drivers::rtu
