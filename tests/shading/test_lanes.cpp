// The lane-wise siblings (core/lanes-inl.h, shading/*-inl.h) against the scalar functions they
// stand in for, lane by lane on random inputs, on every SIMD target compiled in that this CPU
// runs (the others are named on stdout): integer results exactly, floating-point ones within
// kLaneTolerance of the scalar value (relative above 1), the SIMD path's stated tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "support/lane_tolerance.h"

// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "shading/test_lanes.cpp"
#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include "core/lanes-inl.h"
#include "shading/lighting-inl.h"
#include "shading/sampling-inl.h"
#include "shading/shadow_map-inl.h"

#ifndef FACET_TEST_LANES_ONCE
#define FACET_TEST_LANES_ONCE
namespace facet::lanes_test {

using test::kLaneTolerance;
using test::lane_error;

inline glm::vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> normal(0.0f, 1.0f);
  glm::vec3 v(normal(rng), normal(rng), normal(rng));
  return v / glm::length(v);
}

// A w × h texture of random texels with its mip chain.
inline Texture random_texture(std::mt19937& rng, int w, int h) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  Texture texture;
  texture.levels.resize(1);
  texture.levels[0].width = w;
  texture.levels[0].height = h;
  for (int i = 0; i < w * h; ++i)
    texture.levels[0].texels.emplace_back(unit(rng), unit(rng), unit(rng), 1.0f);
  build_mip_chain(texture);
  return texture;
}

// A shadow map of `light` over the box [-2, 2]³, its faces' texels random depths near those of
// the box's floor, some tiles left undrawn.
inline ShadowMap random_shadow_map(std::mt19937& rng, const Light& light, int size) {
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  ShadowMap map = plan_shadow_map(light, size, glm::vec3(-2.0f), glm::vec3(2.0f));
  const int tiles_x = (size + kShadowTile - 1) / kShadowTile;
  const size_t tiles = size_t(tiles_x) * tiles_x, texels = kShadowTile * kShadowTile;
  for (ShadowFace& face : map.faces) {
    face.tiles_x = tiles_x;
    face.depth.assign((tiles + 1) * texels, 1.0f);
    face.tile_drawn.resize(tiles);
    face.tile_offset.resize(tiles);
    for (size_t t = 0; t < tiles; ++t) {
      face.tile_drawn[t] = unit(rng) < 0.8f;
      face.tile_offset[t] = int32_t((face.tile_drawn[t] ? t : tiles) * texels);
      if (face.tile_drawn[t])
        for (size_t i = 0; i < texels; ++i) face.depth[t * texels + i] = 0.9f + 0.1f * unit(rng);
    }
  }
  return map;
}

}  // namespace facet::lanes_test
#endif

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace {

using namespace lanes_test;

const char* target() {
  return hwy::TargetName(HWY_TARGET);
}

// Lanes of random values of a distribution, and the vector of them.
template <typename Distribution>
VF random_lanes(DF df, std::mt19937& rng, Distribution&& distribution, float* out) {
  for (size_t lane = 0; lane < hn::Lanes(df); ++lane) out[lane] = distribution(rng);
  return hn::Load(df, out);
}

struct Stored3 {
  alignas(64) float x[kMaxLanes], y[kMaxLanes], z[kMaxLanes];
  Stored3(DF df, V3 v) {
    hn::Store(v.x, df, x);
    hn::Store(v.y, df, y);
    hn::Store(v.z, df, z);
  }
  glm::vec3 operator[](size_t lane) const { return {x[lane], y[lane], z[lane]}; }
};

V3 load3(DF df, const glm::vec3* values) {
  alignas(64) float x[kMaxLanes], y[kMaxLanes], z[kMaxLanes];
  for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
    x[lane] = values[lane].x;
    y[lane] = values[lane].y;
    z[lane] = values[lane].z;
  }
  return {hn::Load(df, x), hn::Load(df, y), hn::Load(df, z)};
}

std::vector<bool> mask_lanes(DF df, MF m) {
  const DI di;
  alignas(64) int32_t bits[kMaxLanes];
  hn::Store(hn::VecFromMask(di, hn::RebindMask(di, m)), di, bits);
  return std::vector<bool>(bits, bits + hn::Lanes(df));
}

void expect_near3(glm::vec3 lanes, glm::vec3 scalar, const char* what, int trial) {
  for (int c = 0; c < 3; ++c)
    ASSERT_LE(lane_error(lanes[c], scalar[c]), kLaneTolerance)
        << what << " on " << target() << ", trial " << trial << ", component " << c << ": "
        << lanes[c] << " vs " << scalar[c];
}

void CheckVec3Maths() {
  const DF df;
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> value(-100.0f, 100.0f);
  const size_t n = hn::Lanes(df);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<glm::vec3> a(n), b(n);
    alignas(64) float s[kMaxLanes];
    for (size_t lane = 0; lane < n; ++lane) {
      a[lane] = {value(rng), value(rng), value(rng)};
      b[lane] = {value(rng), value(rng), value(rng)};
    }
    const VF sv = random_lanes(df, rng, value, s);
    const V3 va = load3(df, a.data()), vb = load3(df, b.data());
    const Stored3 sum(df, va + vb), difference(df, va - vb), product(df, va * vb),
        scaled(df, va * sv), quotient(df, va / sv), splatted(df, splat(df, a[0]));
    alignas(64) float dots[kMaxLanes];
    hn::Store(dot(va, vb), df, dots);
    const MF first_half = hn::FirstN(df, n / 2);
    const Stored3 selected(df, select(first_half, va, vb));
    for (size_t lane = 0; lane < n; ++lane) {
      // The same operations in the same order as glm's: the same bits.
      ASSERT_EQ(sum[lane], a[lane] + b[lane]) << target();
      ASSERT_EQ(difference[lane], a[lane] - b[lane]) << target();
      ASSERT_EQ(product[lane], a[lane] * b[lane]) << target();
      ASSERT_EQ(scaled[lane], a[lane] * s[lane]) << target();
      ASSERT_EQ(quotient[lane], a[lane] / s[lane]) << target();
      ASSERT_EQ(dots[lane], glm::dot(a[lane], b[lane])) << target();
      ASSERT_EQ(splatted[lane], a[0]) << target();
      ASSERT_EQ(selected[lane], lane < n / 2 ? a[lane] : b[lane]) << target();
    }
  }
}

void CheckPow() {
  const DF df;
  std::mt19937 rng(2);
  std::uniform_real_distribution<float> base(0.0f, 1.0f);
  // Whole exponents (repeated squaring) and fractional ones (exp · log), 0 and beyond 1024.
  const float exponents[] = {0.0f, 1.0f, 2.0f, 5.0f, 32.0f, 100.0f, 1024.0f, 0.5f, 7.25f, 1500.0f};
  for (float e : exponents) {
    for (int trial = 0; trial < 50; ++trial) {
      alignas(64) float x[kMaxLanes], out[kMaxLanes];
      VF vx = random_lanes(df, rng, base, x);
      if (trial == 0) {  // 0^e
        x[0] = 0.0f;
        vx = hn::Load(df, x);
      }
      hn::Store(pow(df, vx, e), df, out);
      for (size_t lane = 0; lane < hn::Lanes(df); ++lane)
        ASSERT_LE(lane_error(out[lane], std::pow(x[lane], e)), kLaneTolerance)
            << "pow on " << target() << ": " << x[lane] << "^" << e;
    }
  }
}

// Lights of every kind: directional, point, a soft spot and a hard-edged one.
std::vector<Light> test_lights() {
  std::vector<Light> lights(4);
  lights[0].type = LightType::kDirectional;
  lights[0].direction = glm::normalize(glm::vec3(0.3f, -1.0f, 0.2f));
  lights[0].color = {1.0f, 0.9f, 0.8f};
  lights[0].irradiance = 3.0f;
  lights[1].position = {0.5f, 2.0f, 0.3f};
  lights[1].power = 400.0f;
  lights[1].color = {0.7f, 0.8f, 1.0f};
  for (int s : {2, 3}) {
    lights[s].type = LightType::kSpot;
    lights[s].position = {-1.0f, 3.0f, 0.5f};
    lights[s].direction = glm::normalize(glm::vec3(0.2f, -1.0f, -0.1f));
    lights[s].power = 900.0f;
    lights[s].cos_outer = std::cos(0.6f);
    lights[s].cos_inner = s == 2 ? std::cos(0.3f) : std::cos(0.6f);
  }
  return lights;
}

void CheckLightIrradiance() {
  const DF df;
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> coordinate(-3.0f, 3.0f);
  const size_t n = hn::Lanes(df);
  const std::vector<Light> lights = test_lights();
  for (int trial = 0; trial < 400; ++trial) {
    const Light& light = lights[trial % lights.size()];
    std::vector<glm::vec3> p(n);
    for (glm::vec3& q : p) q = {coordinate(rng), coordinate(rng), coordinate(rng)};
    if (trial % 8 == 1) p[0] = light.position;  // at the light: it reaches nothing
    V3 to_light;
    MF reaches;
    const Stored3 irradiance(df,
                             light_irradiance(df, light, load3(df, p.data()), to_light, reaches));
    const Stored3 l(df, to_light);
    const std::vector<bool> reached = mask_lanes(df, reaches);
    for (size_t lane = 0; lane < n; ++lane) {
      glm::vec3 scalar_l;
      const glm::vec3 scalar = light_irradiance(light, p[lane], scalar_l);
      const bool scalar_reaches =
          light.type == LightType::kDirectional ||
          glm::dot(light.position - p[lane], light.position - p[lane]) > 0.0f;
      ASSERT_EQ(reached[lane], scalar_reaches) << target() << ", trial " << trial;
      if (!scalar_reaches) continue;
      expect_near3(irradiance[lane], scalar, "light_irradiance", trial);
      expect_near3(l[lane], scalar_l, "light_irradiance's l", trial);
    }
  }
}

// blinn_phong_sums and blinn_phong_radiance together against shade_blinn_phong, with shadows
// off and with a visibility that differs per light and per point.
void CheckBlinnPhong() {
  const DF df;
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> coordinate(-1.5f, 1.5f), unit(0.0f, 1.0f);
  const size_t n = hn::Lanes(df);
  const std::vector<Light> lights = test_lights();
  auto scalar_visibility = [](int light, glm::vec3 p, glm::vec3) {
    return light == 1 ? 0.0f : (p.x > 0.0f ? 0.5f : 1.0f);
  };
  for (int trial = 0; trial < 300; ++trial) {
    const bool shadowed = trial % 2 == 1;
    const glm::vec3 ks = trial % 3 == 0 ? glm::vec3(0.0f) : glm::vec3(unit(rng), unit(rng), 0.5f);
    const float ns = trial % 5 == 0 ? 12.5f : float(1 + trial % 200);
    const glm::vec3 ke(0.01f * unit(rng)), ambient(0.05f * unit(rng));
    std::vector<glm::vec3> p(n), normal(n), to_eye(n), albedo(n);
    for (size_t lane = 0; lane < n; ++lane) {
      p[lane] = {coordinate(rng), coordinate(rng), coordinate(rng)};
      normal[lane] = random_unit(rng);
      to_eye[lane] = random_unit(rng);
      albedo[lane] = {unit(rng), unit(rng), unit(rng)};
    }
    auto visibility = [&](int light, V3 q, V3, MF) {
      if (!shadowed) return hn::Set(df, 1.0f);
      return light == 1
                 ? hn::Zero(df)
                 : hn::IfThenElse(hn::Gt(q.x, hn::Zero(df)), hn::Set(df, 0.5f), hn::Set(df, 1.0f));
    };
    const BlinnPhongSums sums = blinn_phong_sums(df, load3(df, p.data()), load3(df, normal.data()),
                                                 load3(df, to_eye.data()), ks, ns, lights.data(),
                                                 int(lights.size()), visibility);
    const Stored3 radiance(df,
                           blinn_phong_radiance(df, ke, ambient, load3(df, albedo.data()), sums));
    for (size_t lane = 0; lane < n; ++lane) {
      SurfaceSample s;
      s.position = p[lane];
      s.normal = normal[lane];
      s.to_eye = to_eye[lane];
      s.albedo = albedo[lane];
      s.specular = ks;
      s.emission = ke;
      s.shininess = ns;
      const glm::vec3 expected =
          shadowed
              ? shade_blinn_phong(s, lights.data(), int(lights.size()), ambient, scalar_visibility)
              : shade_blinn_phong(s, lights.data(), int(lights.size()), ambient, FullyLit{});
      expect_near3(radiance[lane], expected, "blinn_phong_sums/radiance", trial);
    }
  }
}

void CheckWrapAndTexelIndex() {
  const DF df;
  const DI di;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> whole(-(1 << 22), 1 << 22);
  const float sizes[] = {1.0f, 3.0f, 64.0f, 1000.0f, 4096.0f};
  for (float size : sizes) {
    for (int trial = 0; trial < 200; ++trial) {
      alignas(64) float i[kMaxLanes];
      alignas(64) int32_t out[kMaxLanes];
      for (size_t lane = 0; lane < hn::Lanes(df); ++lane) i[lane] = float(whole(rng));
      hn::Store(wrap(df, hn::Load(df, i), size), di, out);
      for (size_t lane = 0; lane < hn::Lanes(df); ++lane)
        ASSERT_EQ(out[lane], sampling_detail::wrap(int(i[lane]), int(size)))
            << "wrap on " << target() << ": " << i[lane] << " mod " << size;
    }
  }
  TextureLevelView level;
  level.width = 37;
  std::uniform_int_distribution<int> texel(0, 36);
  for (int trial = 0; trial < 200; ++trial) {
    alignas(64) int32_t i[kMaxLanes], j[kMaxLanes], out[kMaxLanes];
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
      i[lane] = texel(rng);
      j[lane] = texel(rng);
    }
    const int c = trial % 4;
    hn::Store(texel_index(level, hn::Load(di, i), hn::Load(di, j), c), di, out);
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane)
      ASSERT_EQ(out[lane], (j[lane] * level.width + i[lane]) * 4 + c) << target();
  }
}

// texel_taps (with prefetch_taps, which changes nothing but the cache) and sample_taps against
// sample_nearest and sample_bilinear, on a texture of odd size, with uvs far outside [0, 1] and
// some beyond 2^23 texels (the `far` lanes, which must be flagged exactly).
void CheckSampleTaps() {
  const DF df;
  std::mt19937 rng(6);
  const Texture texture = random_texture(rng, 37, 21);
  const TextureView view = texture_view(texture);
  const TextureLevelView& level = view.levels[0];
  std::uniform_real_distribution<float> uv(-5.0f, 5.0f);
  std::uniform_real_distribution<float> huge(-1e6f, 1e6f);
  for (TextureFilter filter : {TextureFilter::kNearest, TextureFilter::kBilinear}) {
    for (int trial = 0; trial < 500; ++trial) {
      alignas(64) float u[kMaxLanes], v[kMaxLanes];
      for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
        u[lane] = trial % 7 == 0 && lane == 1 ? huge(rng) : uv(rng);
        v[lane] = uv(rng);
      }
      const TexelTaps taps = texel_taps(df, level, filter, hn::Load(df, u), hn::Load(df, v));
      prefetch_taps(df, level, filter, taps);
      const Stored3 rgb(df, sample_taps(df, level, filter, taps));
      const std::vector<bool> far = mask_lanes(df, taps.far);
      for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
        const float x =
            u[lane] * float(level.width) - (filter == TextureFilter::kBilinear ? 0.5f : 0.0f);
        const float y =
            v[lane] * float(level.height) - (filter == TextureFilter::kBilinear ? 0.5f : 0.0f);
        ASSERT_EQ(far[lane], !(std::abs(x) < 8388608.0f && std::abs(y) < 8388608.0f)) << target();
        if (far[lane]) continue;
        const glm::vec2 at(u[lane], v[lane]);
        const glm::vec4 expected = filter == TextureFilter::kNearest ? sample_nearest(level, at)
                                                                     : sample_bilinear(level, at);
        expect_near3(rgb[lane], glm::vec3(expected), "sample_taps", trial);
      }
    }
  }
}

// texture_lod and sample_trilinear against theirs, over derivatives from magnification to
// beyond the last level, so that lanes of one vector sit on different levels.
void CheckTrilinear() {
  const DF df;
  std::mt19937 rng(7);
  const Texture texture = random_texture(rng, 64, 32);
  const TextureView view = texture_view(texture);
  std::uniform_real_distribution<float> uv(-2.0f, 2.0f), exponent(-9.0f, 2.0f), unit(-1.0f, 1.0f);
  for (int trial = 0; trial < 500; ++trial) {
    alignas(64) float u[kMaxLanes], v[kMaxLanes], dx[2][kMaxLanes], dy[2][kMaxLanes],
        lods[kMaxLanes];
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
      u[lane] = uv(rng);
      v[lane] = uv(rng);
      const float scale = std::exp2(exponent(rng));
      dx[0][lane] = scale * unit(rng);
      dx[1][lane] = scale * unit(rng);
      dy[0][lane] = scale * unit(rng);
      dy[1][lane] = scale * unit(rng);
    }
    const V3 uv_dx{hn::Load(df, dx[0]), hn::Load(df, dx[1]), hn::Zero(df)};
    const V3 uv_dy{hn::Load(df, dy[0]), hn::Load(df, dy[1]), hn::Zero(df)};
    const VF lod = texture_lod(df, view, uv_dx, uv_dy);
    hn::Store(lod, df, lods);
    MF far;
    const Stored3 rgb(df, sample_trilinear(df, view, hn::Load(df, u), hn::Load(df, v), lod, far));
    ASSERT_TRUE(hn::AllFalse(df, far)) << target();
    for (size_t lane = 0; lane < hn::Lanes(df); ++lane) {
      const UvGradient g{{dx[0][lane], dx[1][lane]}, {dy[0][lane], dy[1][lane]}};
      const float expected_lod = texture_lod(view, g);
      ASSERT_LE(lane_error(lods[lane], expected_lod), kLaneTolerance)
          << "texture_lod on " << target();
      // At the scalar λ, so that a λ on a level boundary picks the scalar's levels.
      const glm::vec4 expected = sample_trilinear(view, glm::vec2(u[lane], v[lane]), expected_lod);
      expect_near3(rgb[lane], glm::vec3(expected), "sample_trilinear", trial);
    }
  }
}

// shadow_lookup_point, cube_face_of and shadow_visibility against the scalar lookup on maps of
// every light type, points on and off the maps, and some lanes inactive (which must read 1).
void CheckShadowLookups() {
  const DF df;
  const DI di;
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> coordinate(-2.5f, 2.5f);
  const size_t n = hn::Lanes(df);
  std::vector<Light> lights = test_lights();
  lights[1].position = {0.2f, 0.1f, -0.3f};  // a point light inside the box: all six faces
  for (const Light& light : lights) {
    const ShadowMap map = random_shadow_map(rng, light, 128);
    const ShadowMapView view = shadow_map_view(map);
    for (int trial = 0; trial < 300; ++trial) {
      std::vector<glm::vec3> p(n), normal(n);
      for (size_t lane = 0; lane < n; ++lane) {
        p[lane] = {coordinate(rng), coordinate(rng), coordinate(rng)};
        normal[lane] = random_unit(rng);
      }
      const MF active = hn::FirstN(df, n - trial % 2);
      const V3 vp = load3(df, p.data());
      const Stored3 q(df, shadow_lookup_point(df, view, vp, load3(df, normal.data()), active));
      alignas(64) int32_t faces[kMaxLanes];
      hn::Store(cube_face_of(df, vp), di, faces);
      alignas(64) float visibility[kMaxLanes];
      // At the scalar lookup point, so that both look up the same texels.
      std::vector<glm::vec3> scalar_q(n);
      for (size_t lane = 0; lane < n; ++lane)
        scalar_q[lane] = shadow_lookup_point(view, p[lane], normal[lane]);
      hn::Store(shadow_visibility(df, view, load3(df, scalar_q.data()), active), df, visibility);
      for (size_t lane = 0; lane < n; ++lane) {
        ASSERT_EQ(faces[lane], shadow_detail::cube_face_of(p[lane])) << target();
        const bool on = lane < n - trial % 2;
        if (!on) {
          ASSERT_EQ(q[lane], p[lane]) << target();
          ASSERT_EQ(visibility[lane], 1.0f) << target();
          continue;
        }
        expect_near3(q[lane], scalar_q[lane], "shadow_lookup_point", trial);
        ASSERT_LE(lane_error(visibility[lane], shadow_visibility(view, scalar_q[lane])),
                  kLaneTolerance)
            << "shadow_visibility on " << target() << ", light type " << int(light.type);
      }
    }
  }
}

}  // namespace
}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace facet {
namespace {

HWY_EXPORT(CheckVec3Maths);
HWY_EXPORT(CheckPow);
HWY_EXPORT(CheckLightIrradiance);
HWY_EXPORT(CheckBlinnPhong);
HWY_EXPORT(CheckWrapAndTexelIndex);
HWY_EXPORT(CheckSampleTaps);
HWY_EXPORT(CheckTrilinear);
HWY_EXPORT(CheckShadowLookups);

// Runs `check` once per target this CPU runs, and names those compiled in that it cannot.
template <typename Check>
void on_every_target(Check&& check) {
  const std::vector<int64_t> runnable = hwy::SupportedAndGeneratedTargets();
  ASSERT_FALSE(runnable.empty());
  for (int64_t target = HWY_TARGETS & -HWY_TARGETS, left = HWY_TARGETS; left != 0;
       left &= ~target, target = left & -left)
    if (std::find(runnable.begin(), runnable.end(), target) == runnable.end())
      std::printf("compiled in, not run on this CPU: %s\n", hwy::TargetName(target));
  for (int64_t target : runnable) {
    hwy::SetSupportedTargetsForTest(target);
    check();
    std::printf("checked on %s\n", hwy::TargetName(target));
  }
  hwy::SetSupportedTargetsForTest(0);  // back to the real CPU
}

TEST(Lanes, Vec3MathsIsGlmsBitForBit) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckVec3Maths)(); });
}
TEST(Lanes, PowMatchesStdPow) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckPow)(); });
}
TEST(Lanes, LightIrradianceMatchesTheScalar) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckLightIrradiance)(); });
}
TEST(Lanes, BlinnPhongMatchesShadeBlinnPhong) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckBlinnPhong)(); });
}
TEST(Lanes, WrapAndTexelIndexAreExact) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckWrapAndTexelIndex)(); });
}
TEST(Lanes, NearestAndBilinearTapsMatchTheScalarSamplers) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckSampleTaps)(); });
}
TEST(Lanes, TrilinearAndLodMatchTheScalar) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckTrilinear)(); });
}
TEST(Lanes, ShadowLookupsMatchTheScalar) {
  on_every_target([] { HWY_DYNAMIC_DISPATCH(CheckShadowLookups)(); });
}

}  // namespace
}  // namespace facet
#endif  // HWY_ONCE
