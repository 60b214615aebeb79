// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/depth_span.cpp"
#include "pipeline/depth_span.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Depth of lane block starting at j: the scalar expression, lane-wise. Mul then Add, never a
// fused multiply-add, so the rounding is the scalar path's.
template <class DF, class DI>
HWY_INLINE hn::Vec<DF> span_depth(DF df, DI di, float z_row, float dz_dx, int32_t first_offset,
                                  float depth_offset, int j) {
  const auto offsets =
      hn::Add(hn::Set(di, first_offset + 256 * j), hn::ShiftLeft<8>(hn::Iota(di, 0)));
  const auto z =
      hn::Add(hn::Set(df, z_row), hn::Mul(hn::Set(df, dz_dx), hn::ConvertTo(df, offsets)));
  return hn::Add(z, hn::Set(df, depth_offset));
}

inline float scalar_depth(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                          int j) {
  return (z_row + dz_dx * float(first_offset + 256 * j)) + depth_offset;
}

void DepthTestSpan(float z_row, float dz_dx, int32_t first_offset, float depth_offset, int count,
                   float* HWY_RESTRICT depths, uint32_t* HWY_RESTRICT ids, uint32_t id) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  const int lanes = int(hn::Lanes(df));
  int j = 0;
  for (; j + lanes <= count; j += lanes) {
    const auto z = span_depth(df, di, z_row, dz_dx, first_offset, depth_offset, j);
    const auto d = hn::LoadU(df, depths + j);
    const auto nearer = hn::Lt(z, d);
    hn::StoreU(hn::IfThenElse(nearer, z, d), df, depths + j);
    const auto old_ids = hn::LoadU(du, ids + j);
    hn::StoreU(hn::IfThenElse(hn::RebindMask(du, nearer), hn::Set(du, id), old_ids), du, ids + j);
  }
  for (; j < count; ++j) {
    const float z = scalar_depth(z_row, dz_dx, first_offset, depth_offset, j);
    if (z < depths[j]) {
      depths[j] = z;
      ids[j] = id;
    }
  }
}

void DepthMinSpan(float z_row, float dz_dx, int32_t first_offset, float depth_offset, int count,
                  float* HWY_RESTRICT depths) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const int lanes = int(hn::Lanes(df));
  int j = 0;
  for (; j + lanes <= count; j += lanes) {
    const auto z = span_depth(df, di, z_row, dz_dx, first_offset, depth_offset, j);
    const auto d = hn::LoadU(df, depths + j);
    hn::StoreU(hn::IfThenElse(hn::Lt(z, d), z, d), df, depths + j);
  }
  for (; j < count; ++j) {
    const float z = scalar_depth(z_row, dz_dx, first_offset, depth_offset, j);
    if (z < depths[j]) depths[j] = z;
  }
}

const char* TargetName() {
  return hwy::TargetName(HWY_TARGET);
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
#include <string>

namespace facet {

HWY_EXPORT(DepthTestSpan);
HWY_EXPORT(DepthMinSpan);
HWY_EXPORT(TargetName);

void depth_test_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset, int count,
                     float* depths, uint32_t* ids, uint32_t id) {
  HWY_DYNAMIC_DISPATCH(DepthTestSpan)
  (z_row, dz_dx, first_offset, depth_offset, count, depths, ids, id);
}

void depth_min_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset, int count,
                    float* depths) {
  HWY_DYNAMIC_DISPATCH(DepthMinSpan)(z_row, dz_dx, first_offset, depth_offset, count, depths);
}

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
