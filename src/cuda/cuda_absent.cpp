// The CUDA backend's entry points in a build without it (FACET_CUDA off, or no nvcc).
#include "cuda/cuda_renderer.h"

namespace facet {

std::unique_ptr<FrameBackend> make_cuda_backend() {
  throw InputError("--backend cuda: the CUDA backend is not compiled into this build");
}

std::string cuda_backend_status() {
  return "not compiled in";
}

}  // namespace facet
