// The geometry half of a pass (SPEC §6): vertex → setup → bin, the same for the image and for
// every shadow face, with the pass's ShadingData made over what they wrote.
#include "core/stopwatch.h"
#include "pipeline/stages.h"

namespace facet {

GeometryTimes run_geometry_pass(const SceneData& scene, const FrameLighting& lighting,
                                const FrameView& view, const std::vector<TextureView>& textures,
                                TextureFilter filter, int anisotropy, int threads,
                                GeometryPass& pass) {
  GeometryTimes times;
  Clock::time_point since = Clock::now();
  run_vertex(scene, view, threads, pass.vertices, pass.sources);
  times.vertex_ms = elapsed_ms(since);
  since = Clock::now();
  times.counts = run_setup(pass.vertices, pass.sources, view, threads, pass.setup_chunks,
                           pass.triangles, pass.attributes);
  times.setup_ms = elapsed_ms(since);
  since = Clock::now();
  run_bin(pass.triangles, pass.setup_chunks.ranges, view, threads, pass.bins);
  times.bin_ms = elapsed_ms(since);
  pass.shading = make_shading_data(scene, lighting, pass.vertices, pass.attributes, textures, view,
                                   filter, anisotropy);
  return times;
}

}  // namespace facet
