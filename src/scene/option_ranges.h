// The accepted range of every render option and camera value of SPEC §2-§3, named by its scene
// file key, and the one message for a value outside it: the scene loader gives it with the
// key's file and line, the renderers (validate_camera here, and pipeline/frame_plan.h's
// validate_options, which adds what this build can do and the frame's memory) and so the CLI
// without. The scene layer holds them because the loader, below the pipeline, needs them.
#pragma once

#include <limits>
#include <optional>
#include <string>

#include "facet/facet.h"

namespace facet {

constexpr double kUnbounded = std::numeric_limits<double>::infinity();

// The numbers a value accepts. Every real number must also fit in a float, the type it is
// stored in, so a range unbounded above still refuses 1e39 (and inf and NaN).
struct ValueRange {
  enum Kind {
    kClosed,       // lo <= v <= hi
    kOpen,         // lo < v < hi
    kIntegers,     // whole numbers lo..hi
    kPowersOfTwo,  // whole powers of two lo..hi
  };
  Kind kind;
  double lo, hi;  // either may be ±kUnbounded for kClosed and kOpen

  bool contains(double value) const;
  // What a value must be: "an integer in 1..16", "1, 2, 4 or 8", "in (0, 180)",
  // "finite and >= 0", "finite".
  std::string describe() const;
};

constexpr ValueRange kFinite{ValueRange::kClosed, -kUnbounded, kUnbounded};

struct NamedRange {
  const char* name;  // the scene file's key
  ValueRange range;
  // `"anisotropy" must be an integer in 1..16`
  std::string complaint() const;
};

constexpr NamedRange kFovY{"fov_y", {ValueRange::kOpen, 0, 180}};
// The setup stage relies on near > 0: clipping at z = -w then keeps w > 0 (SPEC §4).
constexpr NamedRange kNearPlane{"near", {ValueRange::kOpen, 0, kUnbounded}};
constexpr NamedRange kFarPlane{"far", {ValueRange::kOpen, 0, kUnbounded}};
// SPEC §4 gives sample positions for these counts.
constexpr NamedRange kMsaa{"msaa", {ValueRange::kPowersOfTwo, 1, 8}};
constexpr NamedRange kAnisotropy{"anisotropy", {ValueRange::kIntegers, 1, 16}};
constexpr NamedRange kShadowMapSize{"shadow_map_size", {ValueRange::kIntegers, 16, 16384}};
constexpr NamedRange kThreads{"threads", {ValueRange::kIntegers, 0, 1024}};
constexpr NamedRange kExposure{"exposure", {ValueRange::kClosed, 0, kUnbounded}};
NamedRange image_width_range(const Limits& limits);
NamedRange image_height_range(const Limits& limits);
// Up to the sample limit, which msaa × ssaa² then bounds more tightly (sample_count_error).
NamedRange ssaa_range(const Limits& limits);

// Values in range on their own that do not go together: the complaint, or nullopt when they do.
std::optional<std::string> sample_count_error(int msaa, int ssaa, const Limits& limits);

// Throw InputError with the message of the first value out of range, the same as the scene
// loader gives for it (without its file and line).
void validate_option_ranges(const RenderOptions& options, const Limits& limits);
constexpr NamedRange kOrthoHeight{"ortho_height", {ValueRange::kOpen, 0, kUnbounded}};

// What makes the camera degenerate (SPEC §2), or nullopt: a value not finite, position equal to
// look_at, a zero up, fov_y outside (0, 180), ortho_height <= 0, or near <= 0 or >= far (near
// and far only where the camera does not fit them itself).
std::optional<std::string> camera_error(const Camera& camera, const CameraNames& names = {});
// Throws InputError with camera_error's message.
void validate_camera(const Camera& camera);
// An up parallel to the view direction leaves the picture's rotation undefined: it is replaced
// by the world axis least aligned with the view (ties: Z, then X, then Y), with the sign of
// up·view: looking straight down with up +Y gives up -Z, +X to the right as on a map. Returns the
// warning to give, or nullopt when the up was fine. The camera must have passed camera_error.
std::optional<std::string> fix_parallel_up(Camera& camera, const CameraNames& names = {});

}  // namespace facet
