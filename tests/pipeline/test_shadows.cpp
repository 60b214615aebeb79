// Shadow maps (SPEC §5, `shadows: map`): shadow edges where the geometry puts them, for a
// directional light (orthographic map), a spot light (perspective map) and a point light whose
// shadow crosses an edge of its cube map. The floor is seen from straight above; every pixel more
// than a safety margin from the analytic shadow edge must be fully lit or fully shadowed. The
// scenes and their analytic shadows are in analytic.h, shared with the ray-shadow tests.
#include <gtest/gtest.h>

#include "pipeline/analytic.h"

namespace facet {
namespace {

using namespace facet::test;

// A 1024² map over these scenes has texels of a few cm, blurred by 3×3 PCF and shifted by the
// slope-scaled bias: pixels within 8 cm of the edge may be partly lit.
constexpr double kMapMargin = 0.08;

TEST(Shadows, DirectionalShadowIsTheOccluderSlidAlongTheLight) {
  check_directional_occluder("shadow_directional", "map", kMapMargin);
}

TEST(Shadows, SpotShadowIsTheOccluderProjectedFromTheLight) {
  check_spot_occluder("shadow_spot", "map", kMapMargin);
}

TEST(Shadows, PointShadowContinuesAcrossCubeFaces) {
  check_point_occluder("shadow_point", "map", kMapMargin);
}

}  // namespace
}  // namespace facet
