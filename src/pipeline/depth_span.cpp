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

// Lanes whose bit is set in `covered`, for the lane block starting at pixel j.
template <class DF>
HWY_INLINE hn::Mask<DF> covered_lanes(DF df, uint32_t covered, int j) {
  const hn::RebindToUnsigned<DF> du;
  const auto bit = hn::Shl(hn::Set(du, 1u), hn::Iota(du, 0));
  return hn::RebindMask(df, hn::Ne(hn::And(hn::Set(du, covered >> j), bit), hn::Zero(du)));
}

// At most 8 lanes: a block row is 8 pixels (raster.h kRasterBlock), all in the tile's row, so
// whole lane blocks are read and written back, unchanged where not covered or not nearer.
using BlockRow = hn::CappedTag<float, 8>;

void DepthTestSpan(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                   uint32_t covered, float* HWY_RESTRICT depths, uint32_t* HWY_RESTRICT ids,
                   uint32_t id) {
  const BlockRow df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::RebindToUnsigned<decltype(df)> du;
  for (int j = 0; j < 8; j += int(hn::Lanes(df))) {
    const auto z = span_depth(df, di, z_row, dz_dx, first_offset, depth_offset, j);
    const auto d = hn::LoadU(df, depths + j);
    const auto nearer = hn::And(covered_lanes(df, covered, j), hn::Lt(z, d));
    hn::StoreU(hn::IfThenElse(nearer, z, d), df, depths + j);
    const auto old_ids = hn::LoadU(du, ids + j);
    hn::StoreU(hn::IfThenElse(hn::RebindMask(du, nearer), hn::Set(du, id), old_ids), du, ids + j);
  }
}

void DepthMinSpan(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                  uint32_t covered, float* HWY_RESTRICT depths) {
  const BlockRow df;
  const hn::RebindToSigned<decltype(df)> di;
  for (int j = 0; j < 8; j += int(hn::Lanes(df))) {
    const auto z = span_depth(df, di, z_row, dz_dx, first_offset, depth_offset, j);
    const auto d = hn::LoadU(df, depths + j);
    const auto nearer = hn::And(covered_lanes(df, covered, j), hn::Lt(z, d));
    hn::StoreU(hn::IfThenElse(nearer, z, d), df, depths + j);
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

void depth_test_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                     uint32_t covered, float* depths, uint32_t* ids, uint32_t id) {
  HWY_DYNAMIC_DISPATCH(DepthTestSpan)
  (z_row, dz_dx, first_offset, depth_offset, covered, depths, ids, id);
}

void depth_min_span(float z_row, float dz_dx, int32_t first_offset, float depth_offset,
                    uint32_t covered, float* depths) {
  HWY_DYNAMIC_DISPATCH(DepthMinSpan)(z_row, dz_dx, first_offset, depth_offset, covered, depths);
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
