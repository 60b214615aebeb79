// The CUDA backend (`--backend cuda`, SPEC §6): the stages of pipeline/ as CUDA kernels, with the
// scene's geometry and textures uploaded once and kept on the GPU between frames. The maths of
// every stage is the CPU's own FACET_HD source (vertex_transform.h, setup_triangle.h, raster.h,
// shade_pixel.h, resolve_pixel.h, shadow_map.h, shading/bvh.h); only the scheduling differs —
// one thread per vertex, triangle or pixel, bins made with a scan and a stable radix sort so that
// each tile still sees its triangles in submission order — in the manner of Laine & Karras,
// "High-Performance Software Rasterization on GPUs" (HPG 2011). This header is plain C++: the
// API layer includes it without nvcc.
#pragma once

#include <memory>
#include <string>

#include "scene/scene.h"

namespace facet {

class CudaRenderer {
 public:
  // Throws InputError when there is no usable GPU (no device, no driver, too old a driver).
  CudaRenderer();
  ~CudaRenderer();
  CudaRenderer(const CudaRenderer&) = delete;
  CudaRenderer& operator=(const CudaRenderer&) = delete;

  // As FrameRenderer::render, on the GPU. Throws InputError for bad options, std::runtime_error
  // for a CUDA failure.
  FrameStats render(const SceneData& scene, const Camera& camera, const RenderOptions& options,
                    Framebuffer& out);

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

// The GPU the backend would use ("NVIDIA H100 80GB HBM3 (sm_90)"), or why there is none.
std::string cuda_device_status(bool& usable);

}  // namespace facet
