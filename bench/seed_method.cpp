// The seed renderer's method against facet's (issue 5, acceptance 5), in one run: the CPU backend
// draws the same frames of one scene twice, once testing every pixel against every triangle of
// the frame at its centre as the seed renderer did (FrameRenderer::RasterMethod::kEveryTriangle:
// no bounding boxes, no tile bins, otherwise facet's own pipeline, so the raster stage is where
// the two differ), once as facet draws it, and prints the medians of the frame and of the
// raster stage, and their ratios.
//   facet_seed_bench [SCENE] [--threads N]      (SCENE: ../shared/scenes/seed.json)
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "api/scene_access.h"
#include "pipeline/frame.h"

namespace {

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

struct Timing {
  double frame_ms, raster_ms;
  int threads;
};

Timing time_frames(facet::FrameRenderer::RasterMethod method, const facet::SceneData& scene,
                   const facet::RenderOptions& options, int frames, int warmup) {
  facet::FrameRenderer renderer(method);
  facet::Framebuffer out;
  for (int i = 0; i < warmup; ++i) renderer.render(scene, scene.camera, options, out);
  std::vector<double> frame, raster;
  int threads = 1;
  for (int i = 0; i < frames; ++i) {
    const facet::FrameStats stats = renderer.render(scene, scene.camera, options, out);
    frame.push_back(stats.total_ms);
    raster.push_back(stats.raster_ms);
    threads = stats.threads;
  }
  return {median(frame), median(raster), threads};
}

}  // namespace

int main(int argc, char** argv) {
  std::string path = "../shared/scenes/seed.json";
  int threads = 0;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--threads") == 0 && i + 1 < argc)
      threads = std::atoi(argv[++i]);
    else
      path = argv[i];
  }
  try {
    const facet::Scene scene = facet::Scene::load(path);
    const facet::SceneData& data = facet::SceneAccess::data(scene);
    facet::RenderOptions options = data.options;
    options.threads = threads;
    using Method = facet::FrameRenderer::RasterMethod;
    const Timing seed = time_frames(Method::kEveryTriangle, data, options, 3, 1);
    const Timing ours = time_frames(Method::kBinned, data, options, 30, 3);
    std::printf("threads %d, %dx%d, %llu triangles\n", ours.threads, options.width, options.height,
                static_cast<unsigned long long>(data.triangle_count()));
    std::printf("seed method: frame %.1f ms, raster %.1f ms\n", seed.frame_ms, seed.raster_ms);
    std::printf("facet:       frame %.2f ms, raster %.2f ms\n", ours.frame_ms, ours.raster_ms);
    std::printf("speed-up:    frame %.0fx, raster %.0fx\n", seed.frame_ms / ours.frame_ms,
                seed.raster_ms / ours.raster_ms);
    std::printf("the seed renderer's own 1.5-2 s per frame / facet's frame: %.0f-%.0fx\n",
                1500 / ours.frame_ms, 2000 / ours.frame_ms);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
