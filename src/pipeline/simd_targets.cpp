// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/simd_targets.cpp"
#include "pipeline/simd_targets.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {

const char* TargetName() {
  return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <strings.h>

#include <string>

#include "facet/facet.h"

namespace facet {

HWY_EXPORT(TargetName);

const char* simd_target_name() {
  return HWY_DYNAMIC_DISPATCH(TargetName)();
}

const char* simd_compiled_targets() {
  static const std::string names = [] {
    std::string list;
    for (int64_t target : hwy::SupportedAndGeneratedTargets())
      list += std::string(list.empty() ? "" : " ") + hwy::TargetName(target);
    return list;
  }();
  return names.c_str();
}

bool cap_simd_target(const char* name) {
  simd_compiled_targets();  // the list stays what this CPU and build have, not what is kept
  for (int64_t target : hwy::SupportedAndGeneratedTargets()) {
    if (strcasecmp(name, hwy::TargetName(target)) != 0) continue;
#if !HWY_COMPILE_ONLY_STATIC  // else the one target compiled is the one there is
    // Highway's bits order the targets: every lower bit is a better one. Here DisableTargets
    // and a ChosenTarget update left facet's kernels on AVX2 (Highway 1.0.3; measured with
    // `facet bench`), so this is the call Highway's own per-target tests make.
    hwy::SetSupportedTargetsForTest(hwy::SupportedTargets() & ~(target - 1));
#endif
    return true;
  }
  return false;
}

}  // namespace facet
#endif  // HWY_ONCE
