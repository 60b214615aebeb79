// snap_vertices (snap_simd.h) against the scalar snap_vertex it must reproduce bit for bit, on
// every SIMD target compiled in and usable here: vertices on and off the screen, beyond the
// guard band, behind the eye, at w = 0, huge and not finite.
#include <gtest/gtest.h>
#include <hwy/targets.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "pipeline/snap_simd.h"

namespace facet {
namespace {

TEST(SnapVertices, EveryTargetMatchesTheScalarSnap) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> near(-1.5f, 1.5f), w_range(0.05f, 50.0f);
  std::uniform_real_distribution<float> exponent(-30.0f, 38.0f);
  const float specials[] = {0.0f,
                            -0.0f,
                            1.0f,
                            -1.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::max(),
                            std::numeric_limits<float>::denorm_min()};
  std::vector<glm::vec4> clip;
  for (int i = 0; i < 20000; ++i) {
    const float w = w_range(rng);
    glm::vec4 c;
    switch (i % 4) {
      case 0:  // in or near the frustum
        c = {near(rng) * w, near(rng) * w, near(rng) * w, w};
        break;
      case 1:  // anywhere, magnitudes up to FLT_MAX, either sign of w
        for (int k = 0; k < 4; ++k)
          c[k] = (rng() & 1 ? -1.0f : 1.0f) * std::pow(2.0f, exponent(rng));
        break;
      case 2:  // one special coordinate
        c = {near(rng) * w, near(rng) * w, near(rng) * w, w};
        c[rng() % 4] = specials[rng() % (sizeof specials / sizeof specials[0])];
        break;
      default:  // on a plane: x = ±w exactly
        c = {w, -w, near(rng) * w, w};
    }
    clip.push_back(c);
  }
  const SetupParams view{800, 600, CullMode::kBack, 0.0f, 0.0f};
  const setup_detail::ClipPlanes planes(view);
  std::vector<SnappedVertex> expected(clip.size());
  for (size_t v = 0; v < clip.size(); ++v) expected[v] = snap_vertex(clip[v], planes, view);
  std::vector<int64_t> targets = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(targets.empty());
  for (int64_t target : targets) {
    hwy::SetSupportedTargetsForTest(target);
    std::vector<SnappedVertex> snapped(clip.size());
    // An odd count, so that the scalar tail runs too.
    snap_vertices(clip.data(), clip.size() - 3, view, snapped.data());
    for (size_t v = 0; v + 3 < clip.size(); ++v) {
      const SnappedVertex &a = snapped[v], &b = expected[v];
      ASSERT_EQ(a.outside, b.outside) << hwy::TargetName(target) << " vertex " << v;
      if (a.outside & (kNotFinite | kUnrepresentable)) continue;  // the snap is not used
      ASSERT_EQ(a.x, b.x) << hwy::TargetName(target) << " vertex " << v;
      ASSERT_EQ(a.y, b.y) << hwy::TargetName(target) << " vertex " << v;
      ASSERT_EQ(std::memcmp(&a.z, &b.z, sizeof a.z), 0) << hwy::TargetName(target) << " " << v;
      ASSERT_EQ(std::memcmp(&a.inv_w, &b.inv_w, sizeof a.inv_w), 0)
          << hwy::TargetName(target) << " vertex " << v;
    }
    std::printf("snapped vertices on %s: bit-identical to snap_vertex\n", hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);
}

}  // namespace
}  // namespace facet
