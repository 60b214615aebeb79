// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/raster_simd.cpp"
#include "pipeline/raster_simd.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <algorithm>

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// dz_dx · float(first_offset + 256·j) for the block's 8 columns: the same in every row.
template <class DF>
HWY_INLINE void column_slopes(DF df, const DepthBlock& b, float* HWY_RESTRICT slopes) {
  const hn::RebindToSigned<DF> di;
  for (int j = 0; j < 8; j += int(hn::Lanes(df))) {
    const auto offsets =
        hn::Add(hn::Set(di, b.first_offset + 256 * j), hn::ShiftLeft<8>(hn::Iota(di, 0)));
    hn::Store(hn::Mul(hn::Set(df, b.dz_dx), hn::ConvertTo(df, offsets)), df, slopes + j);
  }
}

// Depth of row r's lane block starting at column j: the scalar expression, lane-wise, Mul then
// Add, never a fused multiply-add, so the rounding is the scalar path's.
template <class DF>
HWY_INLINE hn::Vec<DF> block_depth(DF df, const DepthBlock& b, const float* slopes, int r, int j) {
  return hn::Add(hn::Add(hn::Set(df, b.z_row[r]), hn::Load(df, slopes + j)),
                 hn::Set(df, b.depth_offset));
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
using EdgeRow = hn::CappedTag<int64_t, 8>;

// j·s for the lanes' columns j = j0, j0 + 1, ... (at most 7), by selecting s, 2s and 4s on the
// bits of j: AVX2 has no 64-bit multiply, and columns stored one by one and read back as a
// vector would stall on the store forwarding.
HWY_INLINE hn::Vec<EdgeRow> column_multiples(int64_t s, int j0) {
  const EdgeRow d64;
  const auto j = hn::Add(hn::Iota(d64, 0), hn::Set(d64, int64_t(j0)));
  auto times_bit = [&](int64_t bit) {
    return hn::IfThenElseZero(hn::Ne(hn::And(j, hn::Set(d64, bit)), hn::Zero(d64)),
                              hn::Set(d64, s * bit));
  };
  return hn::Add(hn::Add(times_bit(1), times_bit(2)), times_bit(4));
}

// Visits each row of the block with its covered columns (bit j: pixel j), skipping rows with
// none: the block's columns, less those where some edge value is negative — the sign bit of
// the three values ORed, as in the scalar walk.
template <typename Row>
HWY_INLINE void for_each_covered_row(const DepthBlock& b, Row&& row) {
  if (b.inside) {
    for (int r = 0; r < b.rows; ++r) row(r, b.columns);
    return;
  }
  const EdgeRow d64;
  constexpr int kEdgeLanes = HWY_LANES(int64_t) < 8 ? int(HWY_LANES(int64_t)) : 8;
  constexpr int kEdgeVectors = 8 / kEdgeLanes;
  hn::Vec<EdgeRow> ramp[3][kEdgeVectors];
  for (int k = 0; k < 3; ++k)
    for (int v = 0; v < kEdgeVectors; ++v)
      ramp[k][v] = column_multiples(b.step_x[k], v * kEdgeLanes);
  for (int r = 0; r < b.rows; ++r) {
    const auto e0 = hn::Set(d64, b.edge[0] + b.step_y[0] * r);
    const auto e1 = hn::Set(d64, b.edge[1] + b.step_y[1] * r);
    const auto e2 = hn::Set(d64, b.edge[2] + b.step_y[2] * r);
    uint32_t outside = 0;
    for (int v = 0; v < kEdgeVectors; ++v) {
      const auto any =
          hn::Or(hn::Or(hn::Add(e0, ramp[0][v]), hn::Add(e1, ramp[1][v])), hn::Add(e2, ramp[2][v]));
      uint8_t bits[8] = {};
      hn::StoreMaskBits(d64, hn::Lt(any, hn::Zero(d64)), bits);
      outside |= uint32_t(bits[0]) << (v * kEdgeLanes);
    }
    const uint32_t covered = b.columns & ~outside;
    if (covered) row(r, covered);
  }
}

// The block's depth test: nearer covered pixels take z, and with kIds the id too.
template <bool kIds>
HWY_INLINE void depth_block(const DepthBlock& b, float* HWY_RESTRICT depths,
                            uint32_t* HWY_RESTRICT ids, size_t stride, uint32_t id) {
  const BlockRow df;
  const hn::RebindToUnsigned<decltype(df)> du;
  alignas(64) float slopes[8];
  column_slopes(df, b, slopes);
  for_each_covered_row(b, [&](int r, uint32_t covered) {
    float* row_depths = depths + r * stride;
    for (int j = 0; j < 8; j += int(hn::Lanes(df))) {
      const auto z = block_depth(df, b, slopes, r, j);
      const auto d = hn::LoadU(df, row_depths + j);
      const auto nearer = hn::And(covered_lanes(df, covered, j), hn::Lt(z, d));
      hn::StoreU(hn::IfThenElse(nearer, z, d), df, row_depths + j);
      if constexpr (kIds) {
        uint32_t* row_ids = ids + r * stride + j;
        hn::StoreU(
            hn::IfThenElse(hn::RebindMask(du, nearer), hn::Set(du, id), hn::LoadU(du, row_ids)), du,
            row_ids);
      }
    }
  });
}

void DepthTestBlock(const DepthBlock& b, float* HWY_RESTRICT depths, uint32_t* HWY_RESTRICT ids,
                    size_t stride, uint32_t id) {
  depth_block<true>(b, depths, ids, stride, id);
}

void DepthMinBlock(const DepthBlock& b, float* HWY_RESTRICT depths, size_t stride) {
  depth_block<false>(b, depths, nullptr, stride, 0);
}

// DepthRows' walk: one vector (or, on narrower targets, a few) per row of kColumns.
template <bool kIds, int kColumns>
HWY_INLINE void depth_rows(const DepthRows& b, float* HWY_RESTRICT depths,
                           uint32_t* HWY_RESTRICT ids, size_t stride, uint32_t id) {
  using RowTag = hn::CappedTag<float, kColumns>;
  const RowTag df;
  const hn::RebindToSigned<RowTag> di;
  const hn::RebindToUnsigned<RowTag> du;
  constexpr int kLanes = HWY_LANES(float) < kColumns ? int(HWY_LANES(float)) : kColumns;
  constexpr int kVectors = kColumns / kLanes;
  hn::Vec<decltype(di)> ramp[3][kVectors];
  hn::Vec<RowTag> slope[kVectors];
  hn::Mask<RowTag> in_range[kVectors];
  for (int v = 0; v < kVectors; ++v) {
    const auto j = hn::Add(hn::Iota(di, 0), hn::Set(di, v * kLanes));
    for (int k = 0; k < 3; ++k) ramp[k][v] = hn::Mul(j, hn::Set(di, b.step_x[k]));
    slope[v] = hn::Mul(hn::Set(df, b.dz_dx),
                       hn::ConvertTo(df, hn::Add(hn::Set(di, b.x_offset), hn::ShiftLeft<8>(j))));
    in_range[v] = covered_lanes(df, uint32_t(b.columns >> (v * kLanes)), 0);
  }
  constexpr int64_t kClamp = int64_t(1) << 30;
  int64_t edge[3] = {b.edge[0], b.edge[1], b.edge[2]};
  for (int r = 0; r < b.rows; ++r) {
    hn::Vec<decltype(di)> e[3];
    for (int k = 0; k < 3; ++k)
      e[k] = hn::Set(di, int32_t(std::min(kClamp, std::max(-kClamp, edge[k]))));
    const auto z_row = hn::Set(df, b.z_ref + b.dz_dy * float(b.y_offset + int64_t(256) * r));
    float* row_depths = depths + r * stride;
    for (int v = 0; v < kVectors; ++v) {
      if (kVectors > 1 && (b.columns >> (v * kLanes) & ((uint64_t(1) << kLanes) - 1)) == 0)
        continue;
      const auto any = hn::Or(hn::Or(hn::Add(e[0], ramp[0][v]), hn::Add(e[1], ramp[1][v])),
                              hn::Add(e[2], ramp[2][v]));
      const auto covered = hn::And(in_range[v], hn::RebindMask(df, hn::Gt(any, hn::Set(di, -1))));
      const auto z = hn::Add(hn::Add(z_row, slope[v]), hn::Set(df, b.depth_offset));
      const auto d = hn::LoadU(df, row_depths + v * kLanes);
      const auto nearer = hn::And(covered, hn::Lt(z, d));
      hn::StoreU(hn::IfThenElse(nearer, z, d), df, row_depths + v * kLanes);
      if constexpr (kIds) {
        uint32_t* row_ids = ids + r * stride + v * kLanes;
        hn::StoreU(
            hn::IfThenElse(hn::RebindMask(du, nearer), hn::Set(du, id), hn::LoadU(du, row_ids)), du,
            row_ids);
      }
    }
    for (int k = 0; k < 3; ++k) edge[k] += b.step_y[k];
  }
}

void DepthTestRows(const DepthRows& b, float* HWY_RESTRICT depths, uint32_t* HWY_RESTRICT ids,
                   size_t stride, uint32_t id) {
  if (b.narrow)
    depth_rows<true, kNarrowColumns>(b, depths, ids, stride, id);
  else
    depth_rows<true, kRowSpanColumns>(b, depths, ids, stride, id);
}

void DepthMinRows(const DepthRows& b, float* HWY_RESTRICT depths, size_t stride) {
  if (b.narrow)
    depth_rows<false, kNarrowColumns>(b, depths, nullptr, stride, 0);
  else
    depth_rows<false, kRowSpanColumns>(b, depths, nullptr, stride, 0);
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace facet {

HWY_EXPORT(DepthTestBlock);
HWY_EXPORT(DepthMinBlock);
HWY_EXPORT(DepthTestRows);
HWY_EXPORT(DepthMinRows);

void depth_test_block(const DepthBlock& block, float* depths, uint32_t* ids, size_t stride,
                      uint32_t id) {
  HWY_DYNAMIC_DISPATCH(DepthTestBlock)(block, depths, ids, stride, id);
}

void depth_min_block(const DepthBlock& block, float* depths, size_t stride) {
  HWY_DYNAMIC_DISPATCH(DepthMinBlock)(block, depths, stride);
}

void depth_test_rows(const DepthRows& rows, float* depths, uint32_t* ids, size_t stride,
                     uint32_t id) {
  HWY_DYNAMIC_DISPATCH(DepthTestRows)(rows, depths, ids, stride, id);
}

void depth_min_rows(const DepthRows& rows, float* depths, size_t stride) {
  HWY_DYNAMIC_DISPATCH(DepthMinRows)(rows, depths, stride);
}

}  // namespace facet
#endif  // HWY_ONCE
