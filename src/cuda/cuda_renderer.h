// The CUDA backend (`--backend cuda`, SPEC §6): the stages of pipeline/ as CUDA kernels, with the
// scene's geometry and textures uploaded once and kept on the GPU between frames. The maths of
// every stage is the CPU's own FACET_HD source (vertex_transform.h, setup_triangle.h, raster.h,
// shade_pixel.h, resolve_pixel.h, shadow_map.h, shading/bvh.h); only the scheduling differs —
// one thread per vertex, triangle or pixel, bins made with a scan and a stable radix sort so that
// each tile still sees its triangles in submission order — in the manner of Laine & Karras,
// "High-Performance Software Rasterization on GPUs" (HPG 2011). This header is plain C++: the
// API layer includes it without nvcc, whether or not the backend is compiled in.
#pragma once

#include <memory>
#include <string>

#include "pipeline/frame_plan.h"

namespace facet {

class CudaRenderer : public FrameBackend {
 public:
  // Throws InputError when there is no usable GPU (no device, no driver, too old a driver).
  CudaRenderer();
  ~CudaRenderer() override;
  CudaRenderer(const CudaRenderer&) = delete;
  CudaRenderer& operator=(const CudaRenderer&) = delete;

  struct Impl;

 protected:
  // The frame on the GPU. Throws std::runtime_error for a CUDA failure.
  FrameStats draw(const SceneData& scene, const FramePlan& plan, Framebuffer& out) override;

 private:
  std::unique_ptr<Impl> impl_;
};

// The GPU the backend would use ("NVIDIA H100 80GB HBM3 (sm_90)"), or why there is none.
std::string cuda_device_status(bool& usable);

// The two functions the API calls, here (cuda_renderer.cu) where the backend is compiled in and
// in cuda_absent.cpp where it is not: the backend, or an InputError saying why there is none;
// and the CUDA line of `facet --version` (SPEC §2).
std::unique_ptr<FrameBackend> make_cuda_backend();
std::string cuda_backend_status();

}  // namespace facet
