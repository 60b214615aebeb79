#include "scene/option_ranges.h"

#include <fmt/core.h>

#include <cmath>
#include <cstdint>
#include <utility>

namespace facet {
namespace {

constexpr double kMaxFloat = std::numeric_limits<float>::max();

void check(const NamedRange& option, double value) {
  if (!option.range.contains(value)) throw InputError(option.complaint());
}

NamedRange positive_integers_up_to(const char* name, int hi) {
  return {name, {ValueRange::kIntegers, 1, double(hi)}};
}

}  // namespace

bool ValueRange::contains(double value) const {
  switch (kind) {
    case kClosed:
      return std::abs(value) <= kMaxFloat && value >= lo && value <= hi;
    case kOpen:
      return std::abs(value) <= kMaxFloat && value > lo && value < hi;
    case kIntegers:
      return value == std::floor(value) && value >= lo && value <= hi;
    case kPowersOfTwo: {
      if (!(value == std::floor(value) && value >= lo && value <= hi)) return false;
      const auto whole = int64_t(value);
      return whole > 0 && (whole & (whole - 1)) == 0;
    }
  }
  return false;
}

std::string ValueRange::describe() const {
  switch (kind) {
    case kClosed:
    case kOpen: {
      const bool open = kind == kOpen;
      if (hi < kUnbounded)
        return fmt::format("in {}{}, {}{}", open ? "(" : "[", lo, hi, open ? ")" : "]");
      if (lo > -kUnbounded) return fmt::format("finite and {} {}", open ? ">" : ">=", lo);
      return "finite";
    }
    case kIntegers:
      return fmt::format("an integer in {}..{}", int64_t(lo), int64_t(hi));
    case kPowersOfTwo: {
      std::string list;
      for (int64_t power = 1; power <= int64_t(hi); power *= 2) {
        if (power < lo) continue;
        if (!list.empty()) list += power * 2 > int64_t(hi) ? " or " : ", ";
        list += std::to_string(power);
      }
      return list;
    }
  }
  return "?";
}

std::string NamedRange::complaint() const {
  return fmt::format("\"{}\" must be {}", name, range.describe());
}

NamedRange image_width_range(const Limits& limits) {
  return positive_integers_up_to("width", limits.max_output_dimension);
}
NamedRange image_height_range(const Limits& limits) {
  return positive_integers_up_to("height", limits.max_output_dimension);
}
NamedRange ssaa_range(const Limits& limits) {
  return positive_integers_up_to("ssaa", limits.max_samples_per_pixel);
}

std::optional<std::string> sample_count_error(int msaa, int ssaa, const Limits& limits) {
  // In double, where no product of ints overflows; it rounds only far over any limit.
  const double samples = double(msaa) * ssaa * ssaa;
  if (samples <= limits.max_samples_per_pixel) return std::nullopt;
  return fmt::format("msaa × ssaa² = {} exceeds {} samples per pixel", samples,
                     limits.max_samples_per_pixel);
}

void validate_option_ranges(const RenderOptions& o, const Limits& limits) {
  check(image_width_range(limits), o.width);
  check(image_height_range(limits), o.height);
  check(kMsaa, o.msaa);
  check(ssaa_range(limits), o.ssaa);
  if (const auto error = sample_count_error(o.msaa, o.ssaa, limits)) throw InputError(*error);
  if (int64_t(o.width) * o.ssaa > limits.max_output_dimension ||
      int64_t(o.height) * o.ssaa > limits.max_output_dimension)
    throw InputError("the supersampled image would be over " +
                     std::to_string(limits.max_output_dimension) + " pixels on a side");
  check(kAnisotropy, o.anisotropy);
  check(kThreads, o.threads);
  check(kShadowMapSize, o.shadow_map_size);
  check(kExposure, o.exposure);
}

std::optional<std::string> camera_error(const Camera& c, const CameraNames& names) {
  for (const auto& [name, vector] :
       {std::pair{names.position, &c.position}, std::pair{names.look_at, &c.look_at},
        std::pair{names.up, &c.up}})
    for (float component : *vector)
      if (!kFinite.contains(component)) return fmt::format("{} must be finite", name);
  if (c.position == c.look_at)
    return fmt::format("{} and {} are the same point: the camera looks nowhere", names.position,
                       names.look_at);
  if (c.up == Vec3{0, 0, 0}) return fmt::format("{} must not be zero", names.up);
  const auto outside = [](const char* name, const ValueRange& range) {
    return fmt::format("{} must be {}", name, range.describe());
  };
  if (c.projection == Projection::kPerspective && !kFovY.range.contains(c.fov_y_degrees))
    return outside(names.fov_y, kFovY.range);
  if (c.projection == Projection::kOrthographic && !kOrthoHeight.range.contains(c.ortho_height))
    return outside(names.ortho_height, kOrthoHeight.range);
  if (c.fx != 0) {
    if (c.projection != Projection::kPerspective)
      return std::string("intrinsics (fx, fy, cx, cy) need a perspective camera");
    for (double v : {c.fx, c.fy, c.cx, c.cy})
      if (!std::isfinite(v)) return std::string("the intrinsics fx, fy, cx, cy must be finite");
    if (!(c.fx > 0 && c.fy > 0)) return std::string("the focal lengths fx and fy must be > 0");
  }
  if (c.fit_depth_range) return std::nullopt;
  if (!kNearPlane.range.contains(c.near_plane)) return outside(names.near_plane, kNearPlane.range);
  if (!kFarPlane.range.contains(c.far_plane)) return outside(names.far_plane, kFarPlane.range);
  if (!(c.far_plane > c.near_plane))
    return fmt::format("{} must be greater than {}", names.far_plane, names.near_plane);
  return std::nullopt;
}

void validate_camera(const Camera& camera) {
  if (const auto error = camera_error(camera)) throw InputError(*error);
}

std::optional<std::string> fix_parallel_up(Camera& c, const CameraNames& names) {
  // In double: the test must not call a nearly-parallel up fine because of float rounding.
  const auto d = [](const Vec3& v) { return std::array<double, 3>{v[0], v[1], v[2]}; };
  const auto position = d(c.position), look_at = d(c.look_at), up = d(c.up);
  std::array<double, 3> view;
  for (int i = 0; i < 3; ++i) view[i] = look_at[i] - position[i];
  const auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  const std::array<double, 3> cross = {view[1] * up[2] - view[2] * up[1],
                                       view[2] * up[0] - view[0] * up[2],
                                       view[0] * up[1] - view[1] * up[0]};
  const double lengths = std::sqrt(dot(view, view) * dot(up, up));
  // The sine of the angle between them: below 1e-6, lookAt's float basis is mostly rounding
  // (its components carry errors of about 6e-8 each). A camera 1 mm off the vertical 8 m up
  // is still well defined.
  if (std::sqrt(dot(cross, cross)) >= 1e-6 * lengths) return std::nullopt;
  const double cosine = dot(view, up);
  int axis = 2;
  for (int candidate : {0, 1})
    if (std::abs(view[candidate]) < std::abs(view[axis])) axis = candidate;
  const Vec3 old_up = c.up;
  c.up = {0, 0, 0};
  c.up[axis] = cosine > 0 ? 1.0f : -1.0f;
  return fmt::format("{} ({}, {}, {}) is parallel to the view direction; using ({}, {}, {})",
                     names.up, old_up[0], old_up[1], old_up[2], c.up[0], c.up[1], c.up[2]);
}

}  // namespace facet
