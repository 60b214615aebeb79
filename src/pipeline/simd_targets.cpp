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
#include <string>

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

}  // namespace facet
#endif  // HWY_ONCE
