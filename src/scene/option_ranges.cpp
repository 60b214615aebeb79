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

std::optional<std::string> depth_range_error(float near_plane, float far_plane) {
  if (far_plane > near_plane) return std::nullopt;
  return fmt::format("\"{}\" must be greater than \"{}\"", kFarPlane.name, kNearPlane.name);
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

void validate_camera(const Camera& c) {
  for (const auto& [name, vector] : {std::pair{"position", &c.position},
                                     std::pair{"look_at", &c.look_at}, std::pair{"up", &c.up}})
    for (float component : *vector) check({name, kFinite}, component);
  check(kFovY, c.fov_y_degrees);
  check(kNearPlane, c.near_plane);
  check(kFarPlane, c.far_plane);
  if (const auto error = depth_range_error(c.near_plane, c.far_plane)) throw InputError(*error);
}

}  // namespace facet
