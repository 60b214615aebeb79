// Highway's foreach_target re-includes this file once per SIMD target (HWY_TARGET_INCLUDE).
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "pipeline/raster_simd.cpp"
#include "pipeline/raster_simd.h"

#include <hwy/foreach_target.h>  // must come before highway.h
#include <hwy/highway.h>

#include <algorithm>
#include <bit>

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

// What each lane of a DepthRows vector of kLanes holds with kSamples samples: pixels side by
// side, each with its samples in pattern order, so lane g of a row is pixel g / kSamples, sample
// g % kSamples. With fewer lanes than samples a pixel spans kPhases vectors, and vector v holds
// phase v % kPhases of its pixel.
template <int kSamples, int kLanes>
struct RowLanes {
  static constexpr int kPhases = kSamples > kLanes ? kSamples / kLanes : 1;
  static constexpr int kPixels = kLanes >= kSamples ? kLanes / kSamples : 1;  // per vector
  alignas(64) int32_t pixel[kPhases * kLanes] = {};  // within the vector's pixels
  alignas(64) int32_t x[kPhases * kLanes] = {};      // the sample's offset in subpixels
  alignas(64) int32_t y[kPhases * kLanes] = {};
  constexpr RowLanes() {
    constexpr SamplePattern pattern = sample_pattern(kSamples);
    for (int g = 0; g < kPhases * kLanes; ++g) {
      pixel[g] = g / kSamples;
      x[g] = int32_t(pattern.offset[g % kSamples][0] * kSampleUnit);
      y[g] = int32_t(pattern.offset[g % kSamples][1] * kSampleUnit);
    }
  }
};
template <int kSamples, int kLanes>
constexpr RowLanes<kSamples, kLanes> kRowLanes{};

// DepthRows' walk over kColumns pixels of kSamples samples a row: the vectors from the first
// taken column's to the last's, each lane's ramp (what it adds to the row's clamped edge value)
// and depth slope made once per call.
template <bool kIds, int kColumns, int kSamples>
HWY_INLINE void depth_rows(const DepthRows& b, float* HWY_RESTRICT depths,
                           uint32_t* HWY_RESTRICT ids, size_t stride, uint32_t id) {
  constexpr int kRowFloats = kColumns * kSamples;
  using RowTag = hn::CappedTag<float, kRowFloats>;
  const RowTag df;
  const hn::RebindToSigned<RowTag> di;
  const hn::RebindToUnsigned<RowTag> du;
  constexpr int kLanes = HWY_LANES(float) < kRowFloats ? int(HWY_LANES(float)) : kRowFloats;
  using Lanes = RowLanes<kSamples, kLanes>;
  constexpr const Lanes& lanes = kRowLanes<kSamples, kLanes>;
  constexpr int kPhases = Lanes::kPhases, kPixels = Lanes::kPixels;
  constexpr int kVectors = kRowFloats / kLanes;
  if (b.columns == 0) return;
  const int first_column = std::countr_zero(b.columns);
  const int last_column = 63 - std::countl_zero(b.columns);
  const int first_vector = first_column * kSamples / kLanes;
  const int last_vector = ((last_column + 1) * kSamples - 1) / kLanes;

  hn::Vec<decltype(di)> phase_ramp[3][kPhases], phase_x[kPhases];
  hn::Vec<RowTag> phase_depth[kPhases];
  hn::Vec<decltype(du)> phase_bit[kPhases];
  for (int p = 0; p < kPhases; ++p) {
    const auto pixel = hn::Load(di, lanes.pixel + p * kLanes);
    const auto ox = hn::Load(di, lanes.x + p * kLanes), oy = hn::Load(di, lanes.y + p * kLanes);
    for (int k = 0; k < 3; ++k)
      phase_ramp[k][p] =
          hn::Add(hn::Mul(pixel, hn::Set(di, b.step_x[k])),
                  hn::Add(hn::Mul(hn::Set(di, b.a[k]), ox), hn::Mul(hn::Set(di, b.b[k]), oy)));
    phase_x[p] = hn::ShiftLeft<8>(pixel);
    // sample_depth_offset: dz_dx · ox + dz_dy · oy, each rounded.
    phase_depth[p] = hn::Add(hn::Mul(hn::Set(df, b.dz_dx), hn::ConvertTo(df, ox)),
                             hn::Mul(hn::Set(df, b.dz_dy), hn::ConvertTo(df, oy)));
    phase_bit[p] = hn::Shl(hn::Set(du, 1u), hn::BitCast(du, pixel));
  }
  hn::Vec<decltype(di)> ramp[3][kVectors];
  hn::Vec<RowTag> slope[kVectors];
  hn::Mask<RowTag> in_range[kVectors];
  for (int v = first_vector; v <= last_vector; ++v) {
    const int p = v % kPhases, first_pixel = v / kPhases * kPixels;
    for (int k = 0; k < 3; ++k)
      ramp[k][v] = hn::Add(hn::Set(di, first_pixel * b.step_x[k]), phase_ramp[k][p]);
    slope[v] = hn::Mul(
        hn::Set(df, b.dz_dx),
        hn::ConvertTo(df, hn::Add(hn::Set(di, b.x_offset + 256 * first_pixel), phase_x[p])));
    const auto taken = hn::And(hn::Set(du, uint32_t(b.columns >> first_pixel)), phase_bit[p]);
    in_range[v] = hn::RebindMask(df, hn::Ne(taken, hn::Zero(du)));
  }
  int64_t edge[3] = {b.edge[0], b.edge[1], b.edge[2]};
  for (int r = 0; r < b.rows; ++r) {
    hn::Vec<decltype(di)> e[3];
    for (int k = 0; k < 3; ++k)
      e[k] = hn::Set(di, int32_t(std::min(kRowSpanLimit, std::max(-kRowSpanLimit, edge[k]))));
    const auto z_row = hn::Set(df, b.z_ref + b.dz_dy * float(b.y_offset + int64_t(256) * r));
    float* row_depths = depths + r * stride;
    for (int v = first_vector; v <= last_vector; ++v) {
      const auto any = hn::Or(hn::Or(hn::Add(e[0], ramp[0][v]), hn::Add(e[1], ramp[1][v])),
                              hn::Add(e[2], ramp[2][v]));
      const auto covered = hn::And(in_range[v], hn::RebindMask(df, hn::Gt(any, hn::Set(di, -1))));
      const auto z = hn::Add(hn::Add(z_row, slope[v]), phase_depth[v % kPhases]);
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

// One sample: narrow or whole rows; more: narrow spans only (the raster cuts wider triangles
// into them).
template <bool kIds>
HWY_INLINE void depth_rows_of(const DepthRows& b, float* HWY_RESTRICT depths,
                              uint32_t* HWY_RESTRICT ids, size_t stride, uint32_t id) {
  switch (b.samples) {
    case 2:
      return depth_rows<kIds, kNarrowColumns, 2>(b, depths, ids, stride, id);
    case 4:
      return depth_rows<kIds, kNarrowColumns, 4>(b, depths, ids, stride, id);
    case 8:
      return depth_rows<kIds, kNarrowColumns, 8>(b, depths, ids, stride, id);
    default:
      if (b.narrow) return depth_rows<kIds, kNarrowColumns, 1>(b, depths, ids, stride, id);
      return depth_rows<kIds, kRowSpanColumns, 1>(b, depths, ids, stride, id);
  }
}

void DepthTestRows(const DepthRows& b, float* HWY_RESTRICT depths, uint32_t* HWY_RESTRICT ids,
                   size_t stride, uint32_t id) {
  depth_rows_of<true>(b, depths, ids, stride, id);
}

void DepthMinRows(const DepthRows& b, float* HWY_RESTRICT depths, size_t stride) {
  depth_rows_of<false>(b, depths, nullptr, stride, 0);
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
