#include "core/srgb.h"

#include <cmath>

namespace facet {
namespace {

struct SrgbTable {
  float to_linear[256];
  SrgbTable() {
    for (int i = 0; i < 256; ++i) {
      const double c = i / 255.0;
      to_linear[i] = float(c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4));
    }
  }
};

}  // namespace

float srgb_code_to_linear(uint8_t code) {
  static const SrgbTable table;
  return table.to_linear[code];
}

}  // namespace facet
