// The exact sRGB decoding function (IEC 61966-2-1), for every loader that reads sRGB-encoded
// colours (textures, PLY vertex colours, textures built from arrays).
#pragma once

#include <array>
#include <cstdint>

namespace facet {

// The piecewise sRGB curve: linear below 0.04045, the 2.4 power above (c in [0, 1]).
double srgb_to_linear(double c);

// The linear value of each 8-bit sRGB code: code/255 through the piecewise sRGB curve (linear
// below 0.04045, the 2.4 power above), computed in double once.
const std::array<float, 256>& srgb_decode_table();

inline float srgb_code_to_linear(uint8_t code) {
  return srgb_decode_table()[code];
}

}  // namespace facet
