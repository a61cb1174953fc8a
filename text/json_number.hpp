// Numbers as JSON text, in the two forms the tree writes them:
//
// - fixed decimals ("12.3400"): the display protocol and the survey log,
//   where the number of places says what the value resolves;
// - the shortest text that reads back as exactly the same double ("12.34",
//   "30.0", "1e-05"): the saved fit, which must restore the very values.
//
// A non-finite number is not JSON: both write null.
#pragma once

#include <cstddef>
#include <string_view>

namespace mwd::text {

// Room for the longest text either function writes: the 309 integer digits
// of the largest double, its sign, the point and the decimals.
inline constexpr std::size_t kJsonNumberMax = 400;

// v with `decimals` places (std::to_chars fixed: exact, ties to even on the
// binary value). Writes at most kJsonNumberMax bytes into out, no NUL;
// returns the length. A value that does not fit is written as null.
std::size_t format_json_fixed(double v, int decimals, char* out) noexcept;

// The shortest digits that read back as v (std::to_chars), laid out as a
// plain decimal with at least one decimal place ("30.0", "0.0001") for
// magnitudes from 1e-4 to below 1e15, otherwise as d.ddde+XX with at least
// two exponent digits ("1e-05", "1e+15"). -0.0 keeps its sign ("-0.0"): it
// must read back as -0.0. This is the layout nlohmann::json's dump() gave the
// fit file; its digits differ only for the ~0.1 % of doubles where
// nlohmann's Grisu2 does not find the shortest ones.
std::size_t format_json_shortest(double v, char* out) noexcept;

// The rule for the sign of a fixed-point number: a value that rounds to zero
// at the places written ("-0.000") is written without its sign. Returns
// fixed without a leading '-' when nothing but zeros and the point follow.
std::string_view drop_sign_of_rounded_zero(std::string_view fixed) noexcept;

}  // namespace mwd::text
