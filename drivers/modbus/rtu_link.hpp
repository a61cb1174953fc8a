// The Modbus-RTU tool link: a libmodbus master that reads the tool's register
// map at a configured rate and hands out RawFrames. See docs/wire-modbus-rtu.md.
#pragma once

#include <memory>

#include "drivers/modbus/rtu_link_config.hpp"
#include "drivers/tool_link.hpp"

namespace mwd::drivers::rtu {

// Validates the configuration (throws std::invalid_argument naming the key)
// and returns a closed link; open() it to start.
std::unique_ptr<ToolLink> make_rtu_link(const RtuLinkConfig& config);

}  // namespace mwd::drivers::rtu
