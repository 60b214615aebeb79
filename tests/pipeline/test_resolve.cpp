// The resolve stage's sRGB encoding against the exact transfer function evaluated in double
// precision (SPEC §4: the exact sRGB curve of clamp(exposure·L, 0, 1), rounded to 8 bits), on
// 4 million values across [0, 1] and on both float neighbours of every code boundary.
#include <gtest/gtest.h>

#include <cmath>

#include "pipeline/stages.h"

namespace facet {
namespace {

double exact_code(double linear) {
  double c = std::clamp(linear, 0.0, 1.0);
  double e = c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
  return e * 255.0 + 0.5;  // the code is floor of this
}

TEST(Resolve, SrgbEncodingIsCorrectlyRounded) {
  std::vector<float> values;
  for (int i = 0; i <= (1 << 22); ++i) values.push_back(float(i) / float(1 << 22));
  for (int k = 0; k < 255; ++k) {  // the linear value where the code changes from k to k+1
    double e = (k + 0.5) / 255.0;
    float t = float(e <= 0.04045 ? e / 12.92 : std::pow((e + 0.055) / 1.055, 2.4));
    values.insert(values.end(), {std::nextafter(t, 0.0f), t, std::nextafter(t, 2.0f)});
  }
  values.insert(values.end(), {-1.0f, 2.0f, NAN, 1e-30f});
  const int width = 1024, height = int((values.size() + width - 1) / width);
  values.resize(size_t(width) * height, 0.0f);

  VisibilityBuffer visibility;
  visibility.width = width;
  visibility.height = height;
  visibility.depth.assign(values.size(), 1.0f);
  std::vector<glm::vec3> linear(values.size());
  for (size_t i = 0; i < values.size(); ++i) linear[i] = glm::vec3(values[i]);
  Framebuffer out;
  RenderOptions size;
  size.width = width;
  size.height = height;
  prepare_framebuffer(size, out);
  run_resolve(linear, visibility, {}, {0, 0, width, height}, out);

  int wrong = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    double exact = std::isnan(values[i]) ? 0.5 : exact_code(values[i]);
    int expected = int(std::floor(exact));
    // A value within float rounding of a boundary may go either way.
    bool tie = std::abs(exact - std::round(exact)) < 1e-4;
    if (out.rgba8[i * 4] != expected && !tie && ++wrong < 10)
      ADD_FAILURE() << "L = " << values[i] << ": " << int(out.rgba8[i * 4]) << ", expected "
                    << expected;
  }
  EXPECT_EQ(wrong, 0);
}

}  // namespace
}  // namespace facet
