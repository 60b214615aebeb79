// facet — a software rasterizer. This is the whole public API: load a scene (a JSON scene
// file, a bare OBJ model, or the built-in demo), adjust its camera and render options, and
// render it into colour and depth buffers the caller can see. SPEC.md is the contract for every
// convention used here (units, colour space, fill rule, depth range).
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "facet/export.h"

namespace facet {

using Vec3 = std::array<float, 3>;

// Bad or over-limit input: a message "FILE[:LINE]: what is wrong" (SPEC §2). The CLI prints it
// as "error: ..." and exits with code 2.
// The message is always one line of at most about 1 KiB: control characters become '?', and a
// longer quote from the file is cut.
class FACET_API InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message);
  // "FILE:LINE: message"; line 0 leaves the line out, an empty file leaves both out.
  InputError(const std::string& file, int line, const std::string& message);
  // The file and line at fault, as given: empty and 0 where none is.
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }

 private:
  std::string file_;
  int line_ = 0;
};

// Input over one of the Limits below, or a read outside Limits::sandbox. Always an error (exit 2),
// even where a merely broken file is only a warning (a texture): the limits guard the machine.
class FACET_API LimitError : public InputError {
 public:
  using InputError::InputError;
};

enum class Projection { kPerspective, kOrthographic };

// The camera of SPEC §3: right-handed, looking down its -Z, OpenGL's perspective or orthographic
// projection.
struct Camera {
  Vec3 position{0, 0, 5};
  Vec3 look_at{0, 0, 0};
  Vec3 up{0, 1, 0};
  Projection projection = Projection::kPerspective;
  float fov_y_degrees = 60;  // perspective
  float ortho_height = 2;    // orthographic: the visible height, in scene units
  float near_plane = 0.1f;
  float far_plane = 100;
  // Set for bare models (SPEC §2): every frame fits near and far to the scene's bounds as this
  // camera sees them, so that moving the camera never clips the model away; near_plane and
  // far_plane are then ignored. Giving them (--near, --far) clears it.
  bool fit_depth_range = false;
  // Perspective only: OpenCV intrinsics in pixels of the rendered image (SPEC §10: pixel centres
  // at integers, so a centred camera has cx = (width - 1) / 2), for off-centre or non-square
  // projections; fx = 0, the default, derives them from fov_y with the principal point centred.
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

// How messages about a camera name its values: the scene file's keys by default; the command
// line names its flags.
struct CameraNames {
  const char* position = "\"position\"";
  const char* look_at = "\"look_at\"";
  const char* up = "\"up\"";
  const char* fov_y = "\"fov_y\"";
  const char* ortho_height = "\"ortho_height\"";
  const char* near_plane = "\"near\"";
  const char* far_plane = "\"far\"";
};

// Throws InputError for a degenerate camera (SPEC §2: position = look_at, a zero or non-finite
// vector, fov_y outside (0, 180), ortho_height <= 0, near <= 0 or >= far). An up parallel to the
// view direction is replaced by the world axis least aligned with it; the warning saying so is
// returned (empty when the camera was fine).
FACET_API std::string check_camera(Camera& camera, const CameraNames& names = {});

// Poses and intrinsics in double precision, matrices row-major (SPEC §10).
using Vec3d = std::array<double, 3>;
using Mat3d = std::array<double, 9>;
using Mat4d = std::array<double, 16>;
constexpr Mat4d kIdentity4 = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};

// The camera-to-world pose, in OpenGL's camera axes (x right, y up, looking down -z), of a camera
// at `position` looking at `target` with `up` toward the top of the picture: glm::lookAt's
// inverse. Throws InputError as check_camera does for a degenerate one.
FACET_API Mat4d look_at_pose(const Vec3d& position, const Vec3d& target,
                             const Vec3d& up = {0, 1, 0});
// OpenCV extrinsics (world to camera: x_cam = R·x_world + t, camera axes x right, y down, z
// forward) and the pose above, each from the other: the pose's rotation is R^T with its y and
// z columns negated, its translation -R^T·t.
FACET_API Mat4d pose_from_opencv(const Mat3d& R, const Vec3d& t);
FACET_API void opencv_from_pose(const Mat4d& pose, Mat3d& R, Vec3d& t);
// The camera of a pose (its 3×3 must be a rotation: orthonormal, determinant +1, to 1e-5, and
// every entry finite, else InputError naming `what`), keeping `base`'s projection and depth range.
FACET_API Camera camera_from_pose(const Mat4d& pose, const Camera& base = {},
                                  const char* what = "pose");
// A camera's pose, and its OpenCV K = [fx 0 cx; 0 fy cy; 0 0 1] for a width × height picture
// (pixel centres at integers); an orthographic camera has no K (InputError).
FACET_API Mat4d camera_pose(const Camera& camera);
FACET_API Mat3d camera_intrinsics(const Camera& camera, int width, int height);
// Sets fx, fy, cx, cy from K (InputError unless K has that form with fx, fy > 0).
FACET_API void set_intrinsics(Camera& camera, const Mat3d& K, const char* what = "K");

// Where Scene::frame puts the camera: on a sphere about the centre of the scene's bounds.
struct Orbit {
  float azimuth_degrees = 0;     // 0 looks down -Z; positive turns counter-clockwise seen from +Y
  float elevation_degrees = 20;  // above the horizontal plane through the centre
  float distance = 0;            // from the centre; 0: the nearest that shows the whole scene
};

// The per-pixel outputs of SPEC §10. Colour (sRGB RGBA) and window depth are always written; each
// other one fills its Framebuffer field when RenderOptions::aovs has aov_bit of it. Non-colour
// outputs come from the front-most triangle at the pixel centre (with MSAA, the sample nearest
// the centre; with SSAA, that of the sample-grid pixel at the centre), never blended.
enum class Aov {
  kColor,        // Framebuffer::rgba8
  kLinear,       // Framebuffer::linear: linear RGB before exposure and clamp
  kDepth,        // Framebuffer::camera_depth: distance along the camera axis, +inf where nothing
  kWindowDepth,  // Framebuffer::depth: the nearest covered sample's window depth, 1 where none
  kNormal,       // Framebuffer::normal: world-space unit normal, interpolated, before normal maps
  kObjectId,     // Framebuffer::object_id: index in the scene's object list, -1 where nothing
  kMaterialId,   // Framebuffer::material_id: index in the scene's material list, -1
  kTriangleId,   // Framebuffer::triangle_id: index of the triangle in its object's mesh, -1
  kUv,           // Framebuffer::uv: texture coordinates (SPEC §4's, v up), 0 where nothing
};
constexpr uint32_t aov_bit(Aov aov) {
  return 1u << unsigned(aov);
}

enum class TextureFilter { kNearest, kBilinear, kTrilinear, kAnisotropic };
enum class CullMode { kBack, kFront, kNone };
enum class ShadowMode { kOff, kMap, kRay };
enum class Backend { kCpu, kCuda };  // kCuda: the CUDA backend (src/cuda/), where compiled in
// Lights that move with the camera (SPEC §2), added to the scene's own: studio (a key, a fill
// and a rim light, and a little ambient), headlight (one light from the eye), none. Bare models
// get studio; scene files none.
enum class LightRig { kStudio, kHeadlight, kNone };
// An axis of the model's own frame, for LoadOptions::up_axis.
enum class Axis { kPlusX, kMinusX, kPlusY, kMinusY, kPlusZ, kMinusZ };

// How the command line and scene files spell each value (SPEC §2, §3), in the order of the
// enum's values: the one table per enum that parsing, error messages, --help and the viewer's
// HUD all read.
template <typename Enum>
struct EnumNames;
template <>
struct EnumNames<TextureFilter> {
  static constexpr std::array<std::string_view, 4> kNames = {"nearest", "bilinear", "trilinear",
                                                             "anisotropic"};
};
template <>
struct EnumNames<Aov> {
  static constexpr std::array<std::string_view, 9> kNames = {
      "color",       "linear",      "depth", "window_depth", "normal", "object_id",
      "material_id", "triangle_id", "uv"};
};
template <>
struct EnumNames<CullMode> {
  static constexpr std::array<std::string_view, 3> kNames = {"back", "front", "none"};
};
template <>
struct EnumNames<ShadowMode> {
  static constexpr std::array<std::string_view, 3> kNames = {"off", "map", "ray"};
};
template <>
struct EnumNames<Backend> {
  static constexpr std::array<std::string_view, 2> kNames = {"cpu", "cuda"};
};
template <>
struct EnumNames<Projection> {
  static constexpr std::array<std::string_view, 2> kNames = {"perspective", "orthographic"};
};
template <>
struct EnumNames<LightRig> {
  static constexpr std::array<std::string_view, 3> kNames = {"studio", "headlight", "none"};
};
template <>
struct EnumNames<Axis> {
  static constexpr std::array<std::string_view, 6> kNames = {"+X", "-X", "+Y", "-Y", "+Z", "-Z"};
};

template <typename Enum>
constexpr std::string_view enum_name(Enum value) {
  return EnumNames<Enum>::kNames[size_t(value)];
}

// Every name of Enum's values, comma-separated: "nearest, bilinear, trilinear, anisotropic".
template <typename Enum>
std::string enum_name_list() {
  std::string list;
  for (std::string_view name : EnumNames<Enum>::kNames) (list += list.empty() ? "" : ", ") += name;
  return list;
}

// The value named `text`. Any other text is an InputError at FILE:LINE (left out as InputError
// leaves them out): `WHAT must be one of nearest, bilinear, trilinear, anisotropic, not "TEXT"`.
template <typename Enum>
Enum parse_enum(std::string_view text, const std::string& what, const std::string& file = {},
                int line = 0) {
  const auto& names = EnumNames<Enum>::kNames;
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == text) return Enum(i);
  throw InputError(
      file, line,
      what + " must be one of " + enum_name_list<Enum>() + ", not \"" + std::string(text) + "\"");
}

// The "image" and "render" blocks of a scene file (SPEC §3), with their defaults.
struct RenderOptions {
  int width = 1280;
  int height = 720;
  Vec3 background{0, 0, 0};  // linear RGB, resolved like every other sample
  // Where nothing is drawn the picture is see-through: alpha is the share of a pixel's samples
  // that were covered, and the colour is the covered samples' own (unpremultiplied), SPEC §3.
  bool transparent_background = false;
  int msaa = 1;  // 1, 2, 4 or 8 samples per pixel (SPEC §4 positions)
  int ssaa = 1;  // N: N×N shaded samples per pixel
  TextureFilter filter = TextureFilter::kTrilinear;
  int anisotropy = 16;
  ShadowMode shadows = ShadowMode::kOff;
  int shadow_map_size = 1024;
  // Keep shadow maps from the previous frame while neither the lights nor the geometry moved
  // (`--cache-shadows`; always on in `facet view`). Off: rebuilt every frame.
  bool cache_shadows = false;
  CullMode cull = CullMode::kBack;
  int threads = 0;  // 0 = all cores
  Backend backend = Backend::kCpu;
  float exposure = 1;
  LightRig light_rig = LightRig::kNone;
  // aov_bit of each output to fill besides colour and window depth (Aov); each costs memory
  // per pixel per frame (linear and normal 12 bytes, uv 8, the others 4).
  uint32_t aovs = 0;
  bool wants(Aov aov) const { return (aovs & aov_bit(aov)) != 0; }
};

// Input limits of SPEC §2; a file over any of them is a LimitError, found before the large
// allocation it would need.
struct Limits {
  uint64_t max_file_bytes = 2ull << 30;
  uint64_t max_triangles = 8'000'000;
  int max_texture_dimension = 16384;
  uint64_t max_texture_bytes_total = 4ull << 30;  // as stored: linear float RGBA with mips
  int max_output_dimension = 16384;
  int max_samples_per_pixel = 64;
  // Estimated working memory of one frame: sample buffers (image × ssaa² × msaa), the output
  // buffers and every shadow map. The default fits SPEC's largest image (16384², msaa 1).
  uint64_t max_frame_bytes = 16ull << 30;
  // Values (numbers, strings, arrays, objects) in a scene file: about 100 bytes each once read.
  uint64_t max_json_values = 1'000'000;
  // Materials of one model's MTL libraries (distinct names; one defined again costs nothing),
  // at kBytesPerMaterial each, where a real model has hundreds.
  uint64_t max_materials = 1'000'000;
  // When not empty, every file read (scene, models, MTL, textures) must resolve, symlinks and
  // ".." followed, to a path inside this folder; anything else is a LimitError naming the path.
  std::string sandbox;

  // The defaults above, lowered to fit the memory this process may really use: the least of
  // its address-space limit (RLIMIT_AS), its cgroup's memory.max and the physical memory. A
  // quarter of that each for decoded textures, for triangles (at kBytesPerTriangle) and for
  // materials (at kBytesPerMaterial), half for a frame, so that an input the machine cannot
  // hold is refused before its large allocation instead of ending in an out-of-memory kill.
  // What `facet` uses where no --max-* flag is given.
  FACET_API static Limits for_this_process();
  // Peak memory per triangle of a loaded and rendered mesh (positions, normals, uvs, tangents,
  // indices, the parse's arrays and a frame's vertex and setup outputs), measured on the
  // shared scans with `facet render --stats`.
  static constexpr uint64_t kBytesPerTriangle = 640;
  // Peak memory per distinct MTL material through to the frame: 2M names took 768 MB.
  static constexpr uint64_t kBytesPerMaterial = 400;
};

struct LoadOptions {
  Limits limits;
  bool strict = false;  // every warning becomes an InputError
  // Bare models only: the model's up axis, turned onto +Y (Z-up is common in PLY and STL), and
  // images that replace map_Kd and the normal map of every material (models without an MTL).
  Axis up_axis = Axis::kPlusY;
  std::string map_kd, map_normal;
};

// What `facet info` prints about a scene.
struct SceneInfo {
  uint64_t triangles = 0;
  uint64_t vertices = 0;
  int objects = 0;
  int materials = 0;
  struct TextureInfo {
    std::string path;
    int width = 0;
    int height = 0;
  };
  std::vector<TextureInfo> textures;
  Vec3 bounds_min{0, 0, 0};
  Vec3 bounds_max{0, 0, 0};
  std::vector<std::string> warnings;  // "FILE[:LINE]: message", in the order raised
  // Every file the load read (the scene file, models, MTL libraries, images), as it was named.
  std::vector<std::string> files;
};

// A mesh from arrays, as Scene::add_mesh reads (and copies) it. Rows of floats per vertex.
struct MeshArrays {
  const float* positions = nullptr;  // vertex_count × 3, finite
  size_t vertex_count = 0;
  const uint32_t* indices = nullptr;  // triangle_count × 3, counter-clockwise = front
  size_t triangle_count = 0;
  const float* normals = nullptr;  // vertex_count × 3, or null: flat face normals
  const float* uvs = nullptr;      // vertex_count × 2 (SPEC §4: v up), or null: all 0
  const float* colors = nullptr;   // vertex_count × 3 linear RGB times kd, or null
};

// An image for Scene::add_texture, rows top first; exactly one of pixels8 and pixels_float.
struct TextureArrays {
  int width = 0, height = 0;
  int channels = 4;                     // 1 (grey), 2 (grey, alpha), 3 (RGB), 4 (RGBA)
  const uint8_t* pixels8 = nullptr;     // 0..255
  const float* pixels_float = nullptr;  // as they are: no clamp
  bool srgb = true;  // colour maps (map_kd, map_ks, map_ke) are sRGB; data maps linear
};

// The Blinn-Phong material of SPEC §3 and §5, with texture ids from Scene::add_texture (-1 none).
struct MaterialParams {
  Vec3 kd{0.8f, 0.8f, 0.8f}, ks{0, 0, 0}, ke{0, 0, 0};
  float ns = 1, d = 1;
  int map_kd = -1, map_ks = -1, map_ke = -1, map_d = -1, map_normal = -1;
  bool alpha_test = false;
};

enum class LightKind { kPoint, kSpot, kDirectional };
// A light as a scene file gives it (SPEC §3); angles are half-angles in degrees.
struct LightParams {
  LightKind kind = LightKind::kPoint;
  Vec3 position{0, 0, 0};
  Vec3 direction{0, -1, 0};  // spot and directional: the way the light travels
  Vec3 color{1, 1, 1};
  float power = 100;                         // point and spot: watts
  float irradiance = 1;                      // directional
  float inner_angle = 20, outer_angle = 30;  // spot
};

class SceneData;

// A loaded scene: geometry, materials, textures, lights, and the camera and options that the
// scene file gave (or their defaults), which the caller may change before rendering.
class FACET_API Scene {
 public:
  // Loads a .json scene or a bare model (.obj, .ply, .stl); a bare model gets a camera framing
  // its bounding sphere that fits its depth range, the studio light rig and no face culling
  // (SPEC §2). Throws InputError.
  static Scene load(const std::string& path, const LoadOptions& options = {});
  // The built-in demo scene, generated in code (no files needed), under the given limits.
  static Scene demo(const LoadOptions& options = {});
  // An empty scene to build in code: SPEC §3's defaults, no objects, no lights.
  explicit Scene(const Limits& limits = {});

  // Building and editing (SPEC §10). Every argument is checked (InputError naming it, or
  // LimitError over the limits); a mesh or texture is prepared once, when it is added, and
  // moving, hiding and relighting between frames prepare nothing again.
  // Returns the texture's id, for MaterialParams.
  int add_texture(const TextureArrays& texture);
  // Returns the material's id (Aov::kMaterialId).
  int add_material(const MaterialParams& material);
  // Returns the object's id (Aov::kObjectId); material -1 is the default (SPEC §3: kd 0.8).
  int add_mesh(const MeshArrays& mesh, int material = -1, const Mat4d& transform = kIdentity4);
  int add_light(const LightParams& light);  // returns the light's index
  void set_light(int light, const LightParams& params);
  void set_transform(int object, const Mat4d& transform);  // object to world, row-major
  Mat4d transform(int object) const;
  void set_visible(int object, bool visible);
  bool visible(int object) const;
  int object_count() const;
  int light_count() const;
  int material_count() const;

  Scene(Scene&&) noexcept;
  Scene& operator=(Scene&&) noexcept;
  ~Scene();

  Camera& camera();
  const Camera& camera() const;
  RenderOptions& options();
  const RenderOptions& options() const;
  SceneInfo info() const;
  // Puts the camera on `orbit`, looking at the centre of the scene's bounds with +Y up. A
  // distance of 0 is the nearest at which the bounding sphere fits the picture's field of view
  // (perspective) or, for an orthographic camera, sets its height to show the whole sphere.
  void frame(const Orbit& orbit = {});
  // Throws what Renderer::render would for the camera and options as they stand: InputError
  // for a value out of range or a feature not in this build, LimitError for a frame over the
  // memory limit.
  void check() const;

 private:
  friend class SceneAccess;  // facet's own stages (src/api/scene_access.h)
  explicit Scene(std::unique_ptr<SceneData> data);
  std::unique_ptr<SceneData> data_;
};

// One rendered frame as the caller sees it; rows top first.
struct Framebuffer {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgba8;  // sRGB; alpha 255 but where the background is transparent
  std::vector<float> depth;    // window depth of the nearest covered sample, 1 where none
  // The outputs of Aov, each filled only when RenderOptions::aovs asks for it (else empty).
  std::vector<float> linear;        // linear RGB before exposure and clamp: width*height*3
  std::vector<float> camera_depth;  // Aov::kDepth: width*height
  std::vector<float> normal;        // width*height*3
  std::vector<float> uv;            // width*height*2
  std::vector<int32_t> object_id, material_id, triangle_id;  // width*height each
};

// visit(buffer, channels) on the Framebuffer vector that holds output `aov` (uint8_t for colour,
// float or int32_t for the others) and its values per pixel: the one table of which field is
// which output, for the code that sizes, writes or hands them over.
template <typename Frame, typename Visit>
decltype(auto) visit_output(Frame& frame, Aov aov, Visit&& visit) {
  switch (aov) {
    case Aov::kColor:
      return visit(frame.rgba8, 4);
    case Aov::kLinear:
      return visit(frame.linear, 3);
    case Aov::kDepth:
      return visit(frame.camera_depth, 1);
    case Aov::kWindowDepth:
      return visit(frame.depth, 1);
    case Aov::kNormal:
      return visit(frame.normal, 3);
    case Aov::kUv:
      return visit(frame.uv, 2);
    case Aov::kObjectId:
      return visit(frame.object_id, 1);
    case Aov::kMaterialId:
      return visit(frame.material_id, 1);
    case Aov::kTriangleId:
      break;
  }
  return visit(frame.triangle_id, 1);
}

// Milliseconds spent in each stage of SPEC §6 for one frame, and triangle counts.
struct FrameStats {
  double vertex_ms = 0, setup_ms = 0, bin_ms = 0, raster_ms = 0, shade_ms = 0, resolve_ms = 0,
         shadow_ms = 0, total_ms = 0;
  uint64_t triangles_in = 0;          // submitted
  uint64_t triangles_after_cull = 0;  // survived frustum and face culling
  uint64_t triangles_after_clip = 0;  // rasterized, after near/far/guard-band clipping
  int shadow_faces_drawn = 0;         // shadow-map faces drawn this frame (0 when cached)
  int threads = 1;
  // Pictures that are probably not what was meant (SPEC §2): nothing visible, no light of any
  // kind. Each "FILE: message", FILE the scene's; the CLI prints them, --strict refuses them.
  std::vector<std::string> warnings;
};

class RendererState;

// Renders scenes. Keeps its working memory between frames, so rendering the same size again
// allocates nothing new.
class FACET_API Renderer {
 public:
  Renderer();
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Renders `scene` with its camera and options into `out` (resized as needed).
  // Throws InputError for options out of range (size, samples, a feature not built here).
  FrameStats render(const Scene& scene, Framebuffer& out);
  // The same with another camera and options than the scene's own (the scene is left as it is).
  FrameStats render(const Scene& scene, const Camera& camera, const RenderOptions& options,
                    Framebuffer& out);

 private:
  std::unique_ptr<RendererState> state_;
};

// The viewer's wireframe overlay: every triangle edge of `scene`, projected as its camera and
// options project the frame, drawn over `frame` (rendered from them, depth included) where the
// frame's depth shows nothing nearer.
FACET_API void draw_wireframe(const Scene& scene, Framebuffer& frame);

// "0.1.0", and the build type ("Release", "Debug").
FACET_API const char* version();
FACET_API const char* build_type();
// The SIMD target the kernels dispatch to on this CPU ("AVX3", "AVX2", "SSE4", …) and every target
// compiled in, space-separated.
FACET_API const char* simd_target();
FACET_API const char* simd_targets_compiled();
// Keeps the kernels to the target `name` ("SSE4", any case) or an older one, so that different
// CPUs render the same bytes; false, changing nothing, unless `name` is compiled in and this CPU
// has it. The CLI calls it with the environment variable FACET_SIMD.
FACET_API bool cap_simd_target(const char* name);
// Whether the CUDA backend is compiled in and, if so, the GPU it would use or why none is usable:
// "not compiled in", "NVIDIA H100 80GB HBM3 (sm_90)", "compiled in; no usable GPU: …".
FACET_API std::string cuda_status();

}  // namespace facet
