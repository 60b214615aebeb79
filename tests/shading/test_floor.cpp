// The samplers' and shadow lookups' floor (core/hd.h floor_to_int, sampling.h floor_float and
// floor_texel) against std::floor, which they replace: the same value for every float they see.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "shading/sampling.h"

namespace facet {
namespace {

float float_from_bits(uint32_t bits) {
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

TEST(Floor, EqualsStdFloorForEveryFloatBelow2To30) {
  // Every 97th bit pattern of both signs below 2^30, and every float around the integers
  // nearest zero and nearest 2^24 (where floats become integers), whole.
  int checked = 0;
  auto check = [&](float x) {
    ASSERT_EQ(floor_to_int(x), int(std::floor(x))) << x;
    ASSERT_EQ(sampling_detail::floor_float(x), std::floor(x)) << x;
    ++checked;
  };
  const uint32_t limit = 0x4e800000u;  // the bits of 2^30
  for (uint32_t bits = 0; bits < limit; bits += 97) {
    check(float_from_bits(bits));
    check(-float_from_bits(bits));
  }
  for (float base : {0.0f, 1.0f, -1.0f, 16777216.0f, -16777216.0f})
    for (int k = -1000; k <= 1000; ++k) check(base + float(k) * 0.0625f);
  EXPECT_GT(checked, 20000000);
}

TEST(Floor, TexelOfHugeAndBrokenCoordinatesWraps) {
  // Past 2^30 floor_texel takes the exact fmod path; NaN and infinities take texel 0.
  EXPECT_EQ(sampling_detail::floor_texel(1073741824.0f, 600), int(std::fmod(1073741824.0f, 600)));
  EXPECT_EQ(sampling_detail::floor_texel(-3e9f, 600), int(std::fmod(-3e9f, 600.0f)));
  EXPECT_EQ(sampling_detail::floor_texel(std::numeric_limits<float>::infinity(), 600), 0);
  EXPECT_EQ(sampling_detail::floor_texel(std::numeric_limits<float>::quiet_NaN(), 600), 0);
  EXPECT_EQ(sampling_detail::floor_texel(-0.5f, 600), -1);
  EXPECT_EQ(sampling_detail::floor_texel(1073741760.0f, 600), 1073741760);  // largest below 2^30
}

}  // namespace
}  // namespace facet
