// Microbenchmarks of the pipeline's inner stages (issue 5), with Google Benchmark:
//   setup     run_setup on N random triangles of a 1920×1080 view, one thread
//   raster    run_raster_tile over one 64×64 tile holding 64 triangles of a given size,
//             1 and 4 samples per pixel
//   sampling  sample_bilinear / sample_trilinear / anisotropic sample_texture on a 1024² texture
//   shading   shade_blinn_phong with 1–4 lights (no shadows)
//   resolve   run_resolve of a 1920×1080 frame, 1 and 4 samples
// Inputs are made here from a fixed seed, so runs are comparable. Frame-level timings are
// `facet bench`'s job (SPEC §9); these isolate one stage each, single-threaded.
//   facet_microbench [--benchmark_filter=REGEX] [--benchmark_min_time=0.2] ...
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "pipeline/frame_data.h"
#include "pipeline/stages.h"
#include "shading/lighting.h"
#include "shading/sampling.h"

namespace facet {
namespace {

// N triangles with vertices straight in clip space (w = 1, so clip = NDC): centres anywhere on a
// width×height screen, each an equilateral-ish triangle of about `edge_pixels` on a side at a
// random angle, counter-clockwise (front-facing), depth in (-0.9, 0.9).
struct RandomTriangles {
  VertexBuffer vertices;
  std::vector<SourceTriangle> sources;
};

RandomTriangles random_triangles(int count, int width, int height, float edge_pixels, float x_lo,
                                 float x_hi, float y_lo, float y_hi, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> ux(x_lo, x_hi), uy(y_lo, y_hi), angle(0.0f, 6.2831853f),
      depth(-0.9f, 0.9f), jitter(0.8f, 1.2f);
  RandomTriangles out;
  for (int i = 0; i < count; ++i) {
    const float cx = ux(rng), cy = uy(rng), a = angle(rng), z = depth(rng);
    const float r = edge_pixels / std::sqrt(3.0f);  // circumradius of an equilateral triangle
    for (int k = 0; k < 3; ++k) {
      // Counter-clockwise in pixels with y up = counter-clockwise in NDC.
      const float t = a + 2.0943951f * float(k);
      const float px = cx + r * jitter(rng) * std::cos(t), py = cy + r * jitter(rng) * std::sin(t);
      const glm::vec4 clip(px / float(width) * 2.0f - 1.0f, py / float(height) * 2.0f - 1.0f,
                           z + 0.01f * float(k), 1.0f);
      out.vertices.clip.push_back(clip);
      out.vertices.world.push_back(glm::vec3(clip));
      out.vertices.normal.push_back({0.0f, 0.0f, 1.0f});
      out.vertices.tangent.push_back({1.0f, 0.0f, 0.0f, 1.0f});
      out.vertices.uv.push_back({px / 64.0f, py / 64.0f});
    }
    const uint32_t base = uint32_t(i) * 3;
    out.sources.push_back({{base, base + 1, base + 2}, 0, false, false});
  }
  return out;
}

FrameView make_view(int width, int height, int samples) {
  FrameView view;
  view.width = width;
  view.height = height;
  view.samples = samples;
  view.cull = CullMode::kNone;
  return view;
}

// Triangles set up and binned for one kTileSize² image (one tile) of `samples` samples.
struct TileScene {
  RandomTriangles in;
  FrameView view;
  std::vector<TriangleSetup> triangles;
  std::vector<TriangleAttributes> attributes;
  TileBins bins;
};
TileScene tile_scene(RandomTriangles in, int samples) {
  TileScene t{std::move(in), make_view(kTileSize, kTileSize, samples), {}, {}, {}};
  SetupChunks chunks;
  run_setup(t.in.vertices, t.in.sources, t.view, 1, chunks, t.triangles, t.attributes);
  run_bin(t.triangles, t.view, 1, t.bins);
  return t;
}

// ---- setup ----------------------------------------------------------------------------------

void BM_Setup(benchmark::State& state) {
  const int count = int(state.range(0));
  const float edge = float(state.range(1));
  RandomTriangles in = random_triangles(count, 1920, 1080, edge, 0, 1920, 0, 1080, 1);
  const FrameView view = make_view(1920, 1080, 1);
  SetupChunks chunks;
  std::vector<TriangleSetup> out;
  std::vector<TriangleAttributes> attributes;
  for (auto _ : state) {
    SetupCounts counts = run_setup(in.vertices, in.sources, view, 1, chunks, out, attributes);
    benchmark::DoNotOptimize(counts);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * count);
  // Time per triangle (shown with an SI prefix: "99n" is 99 ns).
  state.counters["s/tri"] = benchmark::Counter(
      double(count), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_Setup)
    ->ArgNames({"tris", "edge_px"})
    ->Args({10000, 4})
    ->Args({10000, 32})
    ->Args({100000, 4})
    ->Unit(benchmark::kMicrosecond);

// The binning that follows setup, for the same triangles.
void BM_Bin(benchmark::State& state) {
  const int count = int(state.range(0));
  RandomTriangles in = random_triangles(count, 1920, 1080, 8, 0, 1920, 0, 1080, 2);
  const FrameView view = make_view(1920, 1080, 1);
  SetupChunks chunks;
  std::vector<TriangleSetup> triangles;
  std::vector<TriangleAttributes> attributes;
  run_setup(in.vertices, in.sources, view, 1, chunks, triangles, attributes);
  TileBins bins;
  for (auto _ : state) {
    run_bin(triangles, view, 1, bins);
    benchmark::DoNotOptimize(bins.triangles.data());
  }
  state.SetItemsProcessed(state.iterations() * count);
}
BENCHMARK(BM_Bin)->ArgNames({"tris"})->Arg(100000)->Unit(benchmark::kMicrosecond);

// ---- raster ---------------------------------------------------------------------------------

// One 64×64 image (one tile) with 64 triangles of about edge_px pixels on a side, all inside it;
// samples 1 or 4. Reports triangles/s, px/tri (mean covered pixels) and px (covered pixels/s).
void BM_RasterTile(benchmark::State& state) {
  const float edge = float(state.range(0));
  const int samples = int(state.range(1));
  constexpr int kTriangles = 64;
  const float margin = std::min(edge * 0.7f, 31.0f);
  const TileScene t =
      tile_scene(random_triangles(kTriangles, kTileSize, kTileSize, edge, margin,
                                  kTileSize - margin, margin, kTileSize - margin, 3),
                 samples);
  std::vector<uint32_t> ids(kTilePixels * samples);
  std::vector<float> depth(ids.size());
  const TileSamples tile{0, 0, samples, ids.data(), depth.data()};
  SceneData scene;
  const ShadingData alpha = make_shading_data(scene, FrameLighting{}, t.in.vertices, t.attributes,
                                              {}, t.view, TextureFilter::kBilinear, 1);
  double area = 0;  // pixels covered, summed over triangles (overdraw included)
  for (const TriangleAttributes& a : t.attributes)
    area += double(a.area2) / 2.0 / double(kSubpixelScale) / double(kSubpixelScale);
  for (auto _ : state) {
    run_raster_tile(0, t.bins, t.triangles, alpha, kTileSize, kTileSize, tile);
    benchmark::DoNotOptimize(depth.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(t.triangles.size()));
  state.counters["px/tri"] = area / double(std::max<size_t>(1, t.triangles.size()));
  state.counters["px"] = benchmark::Counter(area, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RasterTile)
    ->ArgNames({"edge_px", "samples"})
    ->ArgsProduct({{2, 8, 24, 64}, {1, 4}})
    ->Unit(benchmark::kMicrosecond);

// ---- sampling -------------------------------------------------------------------------------

const Texture& test_texture() {
  static const Texture texture = [] {
    Texture t;
    t.path = "noise";
    TextureLevel level;
    level.width = level.height = 1024;
    std::mt19937 rng(4);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    level.texels.resize(size_t(1024) * 1024);
    for (glm::vec4& texel : level.texels) texel = {u(rng), u(rng), u(rng), 1.0f};
    t.levels.push_back(std::move(level));
    build_mip_chain(t);
    return t;
  }();
  return texture;
}

// 4096 points scattered over the texture: lookups that miss the cache as real scenes' do.
std::vector<glm::vec2> sample_points() {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-2.0f, 2.0f);
  std::vector<glm::vec2> points(4096);
  for (glm::vec2& p : points) p = {u(rng), u(rng)};
  return points;
}

// A screen-space walk: neighbouring samples a fraction of a texel apart (the coherent case).
std::vector<glm::vec2> coherent_points() {
  std::vector<glm::vec2> points(4096);
  for (int i = 0; i < 4096; ++i)
    points[i] = {float(i % 64) * 0.7f / 1024.0f, float(i / 64) * 0.7f / 1024.0f};
  return points;
}

template <typename Sample>
void run_sampling(benchmark::State& state, Sample&& sample) {
  const std::vector<glm::vec2> points = state.range(0) ? coherent_points() : sample_points();
  for (auto _ : state) {
    glm::vec4 sum(0.0f);
    for (const glm::vec2& p : points) sum += sample(p);
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(points.size()));
  state.SetLabel(state.range(0) ? "coherent" : "scattered");
}

void BM_SampleBilinear(benchmark::State& state) {
  const TextureView t = texture_view(test_texture());
  run_sampling(state, [&](glm::vec2 uv) { return sample_bilinear(t.levels[0], uv); });
}
BENCHMARK(BM_SampleBilinear)->ArgNames({"coherent"})->Arg(0)->Arg(1);

void BM_SampleTrilinear(benchmark::State& state) {
  const TextureView t = texture_view(test_texture());
  run_sampling(state, [&](glm::vec2 uv) { return sample_trilinear(t, uv, 1.3f); });
}
BENCHMARK(BM_SampleTrilinear)->ArgNames({"coherent"})->Arg(0)->Arg(1);

// The whole sample_texture path (λ from the gradient, then the filter) for trilinear and 16×
// anisotropic, with a footprint 8:1 stretched along u (8 probes at 16×).
void BM_SampleTextureTrilinear(benchmark::State& state) {
  const TextureView t = texture_view(test_texture());
  const UvGradient g{{8.0f / 1024.0f, 0.0f}, {0.0f, 1.0f / 1024.0f}};
  run_sampling(
      state, [&](glm::vec2 uv) { return sample_texture(t, uv, g, TextureFilter::kTrilinear, 1); });
}
BENCHMARK(BM_SampleTextureTrilinear)->ArgNames({"coherent"})->Arg(0)->Arg(1);

void BM_SampleAnisotropic(benchmark::State& state) {
  const TextureView t = texture_view(test_texture());
  const UvGradient g{{8.0f / 1024.0f, 0.0f}, {0.0f, 1.0f / 1024.0f}};
  state.counters["probes"] = anisotropic_footprint(t, g, 16).probes;
  run_sampling(state, [&](glm::vec2 uv) {
    return sample_texture(t, uv, g, TextureFilter::kAnisotropic, 16);
  });
}
BENCHMARK(BM_SampleAnisotropic)->ArgNames({"coherent"})->Arg(0)->Arg(1);

// ---- shading --------------------------------------------------------------------------------

void BM_ShadeBlinnPhong(benchmark::State& state) {
  const int light_count = int(state.range(0));
  std::vector<Light> lights;
  for (int i = 0; i < light_count; ++i) {
    Light light;
    if (i % 2 == 1) {
      light.type = LightType::kDirectional;
      light.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.2f * float(i)));
      light.irradiance = 1.0f;
    } else {
      light.type = LightType::kPoint;
      light.position = {2.0f * float(i), 4.0f, 1.0f};
      light.power = 500.0f;
    }
    light.color = glm::vec3(1.0f, 0.9f, 0.8f);
    lights.push_back(light);
  }
  // 1024 surface points on a hemisphere of normals, glossy.
  std::vector<SurfaceSample> surfaces(1024);
  std::mt19937 rng(6);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (SurfaceSample& s : surfaces) {
    s.position = {u(rng) * 3.0f, 0.0f, u(rng) * 3.0f};
    s.normal = glm::normalize(glm::vec3(u(rng), 1.5f, u(rng)));
    s.to_eye = glm::normalize(glm::vec3(0.0f, 2.0f, 5.0f) - s.position);
    s.albedo = {0.8f, 0.5f, 0.3f};
    s.specular = glm::vec3(0.3f);
    s.shininess = 48.0f;
  }
  const glm::vec3 ambient(0.03f);
  for (auto _ : state) {
    glm::vec3 sum(0.0f);
    for (const SurfaceSample& s : surfaces)
      sum += shade_blinn_phong(s, lights.data(), light_count, ambient, FullyLit{});
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * int64_t(surfaces.size()));
}
BENCHMARK(BM_ShadeBlinnPhong)->ArgNames({"lights"})->DenseRange(1, 4);

// The shade stage on one 64×64 tile of 256 overlapping 8-px triangles (one sample, every pixel
// covered), a bilinear-mapped glossy material under two point lights: run_shade_tile (the SIMD
// path, shade_simd.h) against the scalar reference shade_visible_pixel on the same pixels.
void BM_ShadeTile(benchmark::State& state) {
  const bool simd = state.range(0) != 0;
  const TileScene t =
      tile_scene(random_triangles(256, kTileSize, kTileSize, 8, 0, kTileSize, 0, kTileSize, 7), 1);
  SceneData scene;
  scene.textures.push_back(test_texture());
  Material material;
  material.kd = {0.9f, 0.8f, 0.7f};
  material.ks = glm::vec3(0.3f);
  material.ns = 48.0f;
  material.map_kd = 0;
  scene.materials.push_back(material);
  for (int i = 0; i < 2; ++i) {
    Light light;
    light.position = {float(i) - 0.5f, 0.5f, 2.0f};
    light.power = 50.0f;
    scene.lights.push_back(light);
  }
  std::vector<TextureView> views;
  make_texture_views(scene.textures, views);
  const FrameLighting lighting{scene.lights, scene.ambient};
  const ShadingData shading = make_shading_data(scene, lighting, t.in.vertices, t.attributes, views,
                                                t.view, TextureFilter::kBilinear, 1);
  std::vector<uint32_t> ids(kTilePixels);
  std::vector<float> depth(kTilePixels);
  const TileSamples tile{0, 0, 1, ids.data(), depth.data()};
  run_raster_tile(0, t.bins, t.triangles, shading, kTileSize, kTileSize, tile);
  int covered = 0;
  for (uint32_t id : ids) covered += id != kNoTriangle;
  const ShadeInputs inputs{shading, &t.triangles, glm::vec3(0.0f), ShadowSource{}};
  std::vector<glm::vec3> linear(kTilePixels);
  for (auto _ : state) {
    if (simd) {
      run_shade_tile(inputs, kTileSize, kTileSize, tile, linear.data());
    } else {
      for (int y = 0; y < kTileSize; ++y)
        for (int x = 0; x < kTileSize; ++x)
          linear[tile.pixel(x, y)] =
              shade_visible_pixel(shading, t.triangles.data(), &ids[tile.pixel(x, y)], 1, x, y,
                                  inputs.background, FullyLit{});
    }
    benchmark::DoNotOptimize(linear.data());
  }
  state.counters["px"] = benchmark::Counter(covered, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_ShadeTile)->ArgNames({"simd"})->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// ---- resolve --------------------------------------------------------------------------------

void BM_Resolve(benchmark::State& state) {
  const int samples = int(state.range(0));
  constexpr int kWidth = 1920, kHeight = 1080;
  std::vector<glm::vec3> linear(size_t(kWidth) * kHeight);
  VisibilityBuffer visibility;
  visibility.width = kWidth;
  visibility.height = kHeight;
  visibility.samples = samples;
  visibility.depth.resize(linear.size() * samples);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.2f);
  for (glm::vec3& c : linear) c = {u(rng), u(rng), u(rng)};
  for (float& d : visibility.depth) d = u(rng) / 1.2f;
  Framebuffer out;
  RenderOptions size;
  size.width = kWidth;
  size.height = kHeight;
  prepare_framebuffer(size, out);
  for (auto _ : state) {
    run_resolve(linear, visibility, {}, {0, 0, kWidth, kHeight}, out);
    benchmark::DoNotOptimize(out.rgba8.data());
  }
  state.SetItemsProcessed(state.iterations() * int64_t(kWidth) * kHeight);
}
BENCHMARK(BM_Resolve)->ArgNames({"samples"})->Arg(1)->Arg(4)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace facet

BENCHMARK_MAIN();
