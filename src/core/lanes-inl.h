// glm::vec3 maths a vector of lanes at a time, for facet's Highway kernels: the lane-wise
// siblings (*-inl.h) of the scalar shading headers build on these. Each operation is glm's, in
// glm's order, so a lane computes what the scalar expression computes.
//
// Highway's per-target include guard: the file is included once for each SIMD target that
// foreach_target.h compiles (HWY_TARGET_TOGGLE flips between them).
#if defined(FACET_CORE_LANES_INL_H_) == defined(HWY_TARGET_TOGGLE)
#ifdef FACET_CORE_LANES_INL_H_
#undef FACET_CORE_LANES_INL_H_
#else
#define FACET_CORE_LANES_INL_H_
#endif

#include <hwy/highway.h>

#include <glm/vec3.hpp>

HWY_BEFORE_NAMESPACE();
namespace facet {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

using DF = hn::ScalableTag<float>;
using DI = hn::RebindToSigned<DF>;
using VF = hn::Vec<DF>;
using VI = hn::Vec<DI>;
using MF = hn::Mask<DF>;

constexpr int kMaxLanes = 16;  // AVX-512's floats; narrower targets use the first lanes
static_assert(HWY_LANES(float) <= kMaxLanes, "staging arrays of kMaxLanes hold one vector");

struct V3 {
  VF x, y, z;
};
HWY_INLINE V3 splat(DF df, glm::vec3 v) {
  return {hn::Set(df, v.x), hn::Set(df, v.y), hn::Set(df, v.z)};
}
HWY_INLINE V3 operator+(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
HWY_INLINE V3 operator-(V3 a, V3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
HWY_INLINE V3 operator*(V3 a, V3 b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}
HWY_INLINE V3 operator*(V3 a, VF s) {
  return {a.x * s, a.y * s, a.z * s};
}
HWY_INLINE V3 operator/(V3 a, VF s) {
  return {a.x / s, a.y / s, a.z / s};
}
// glm's order: (x + y) + z.
HWY_INLINE VF dot(V3 a, V3 b) {
  return (a.x * b.x + a.y * b.y) + a.z * b.z;
}
HWY_INLINE V3 select(MF m, V3 a, V3 b) {
  return {hn::IfThenElse(m, a.x, b.x), hn::IfThenElse(m, a.y, b.y), hn::IfThenElse(m, a.z, b.z)};
}

}  // namespace HWY_NAMESPACE
}  // namespace facet
HWY_AFTER_NAMESPACE();

#endif  // FACET_CORE_LANES_INL_H_
