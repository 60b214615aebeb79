// The one function of Highway's library that facet's header-only use of Highway reaches, for the
// Windows build, which has no libhwy (Debian packages none for MinGW-w64). That build compiles
// only Highway's static target (HWY_COMPILE_ONLY_STATIC, cmake/windows-deps.cmake), so the
// targets this machine can run, out of those compiled, are that one: the executable itself
// already requires its instructions.
#include <hwy/targets.h>

#if !HWY_COMPILE_ONLY_STATIC
#error "this replaces libhwy only where Highway is compiled for its static target alone"
#endif

namespace hwy {

int64_t SupportedTargets() {
  return HWY_STATIC_TARGET;
}

}  // namespace hwy
