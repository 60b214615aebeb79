// The Python module facet._facet (SPEC §10), over include/facet/ alone: scenes loaded or built
// from numpy arrays, cameras from a look-at, an OpenGL pose or OpenCV's K and [R|t], and a
// renderer that returns its outputs as numpy arrays over facet's own buffers (no copy), with the
// GIL released while it renders. Arguments are checked here, before facet sees them, so that a
// wrong dtype or shape is a TypeError or ValueError naming the argument; bad data (NaN, an index
// out of range) is facet's InputError, raised as facet.InputError with .file and .line.
#include <nanobind/nanobind.h>
#include <nanobind/ndarray.h>
#include <nanobind/stl/string.h>
#include <nanobind/stl/vector.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "facet/facet.h"
#include "facet/image_file.h"

namespace nb = nanobind;
using namespace nb::literals;

namespace {

nb::object g_input_error, g_limit_error;  // facet.InputError and its subclass facet.LimitError

std::string python_type_name(nb::handle object) {
  return nb::cast<std::string>(nb::type_name(object.type()));
}

// ---- Arrays in -----------------------------------------------------------------------------

// A numpy (or other DLPack) array, or a TypeError naming `what`.
nb::ndarray<nb::ro, nb::device::cpu> as_array(nb::handle object, const char* what,
                                              const char* expected) {
  nb::ndarray<nb::ro, nb::device::cpu> array;
  if (!nb::try_cast(object, array, false))
    throw nb::type_error((std::string(what) + " must be a numpy array " + expected + ", not " +
                          python_type_name(object))
                             .c_str());
  return array;
}

std::string shape_text(const nb::ndarray<nb::ro, nb::device::cpu>& a) {
  std::string text = "(";
  for (size_t i = 0; i < a.ndim(); ++i) text += (i ? ", " : "") + std::to_string(a.shape(i));
  return text + (a.ndim() == 1 ? ",)" : ")");
}

std::string dtype_text(const nb::dlpack::dtype& t) {
  const char* kind = t.code == uint8_t(nb::dlpack::dtype_code::Float)  ? "float"
                     : t.code == uint8_t(nb::dlpack::dtype_code::Int)  ? "int"
                     : t.code == uint8_t(nb::dlpack::dtype_code::UInt) ? "uint"
                     : t.code == uint8_t(nb::dlpack::dtype_code::Bool) ? "bool"
                                                                       : "complex";
  return kind + std::to_string(t.bits);
}

// Row-major and dense: numpy's C order.
bool c_contiguous(const nb::ndarray<nb::ro, nb::device::cpu>& a) {
  if (a.size() == 0) return true;  // nothing to lay out
  int64_t expected = 1;
  for (size_t i = a.ndim(); i-- > 0;) {
    if (a.shape(i) != 1 && a.stride(i) != expected) return false;
    expected *= int64_t(a.shape(i));
  }
  return true;
}

void check_contiguous(const nb::ndarray<nb::ro, nb::device::cpu>& a, const char* what) {
  if (!c_contiguous(a))
    throw nb::value_error(
        (std::string(what) + " must be C-contiguous (numpy.ascontiguousarray makes it so)")
            .c_str());
}

// An (N, columns) float32 or float64 array as float32 values; empty for None where optional.
std::vector<float> float_rows(nb::handle object, const char* what, size_t columns,
                              bool optional = false) {
  if (object.is_none()) {
    if (optional) return {};
    throw nb::type_error((std::string(what) + " must not be None").c_str());
  }
  const std::string expected = "(N, " + std::to_string(columns) + ")";
  const auto a = as_array(object, what, ("of float32 of shape " + expected).c_str());
  const bool f32 = a.dtype() == nb::dtype<float>(), f64 = a.dtype() == nb::dtype<double>();
  if (!f32 && !f64)
    throw nb::type_error(
        (std::string(what) + " must be float32 or float64, not " + dtype_text(a.dtype())).c_str());
  if (a.ndim() != 2 || a.shape(1) != columns)
    throw nb::value_error(
        (std::string(what) + " must have shape " + expected + ", not " + shape_text(a)).c_str());
  check_contiguous(a, what);
  const size_t count = a.shape(0) * columns;
  std::vector<float> values(count);
  if (f32)
    std::memcpy(values.data(), a.data(), count * sizeof(float));
  else
    for (size_t i = 0; i < count; ++i) values[i] = float(static_cast<const double*>(a.data())[i]);
  return values;
}

// Integer triangle indices, (M, 3) or flat (3M,), as uint32.
std::vector<uint32_t> triangle_indices(nb::handle object) {
  if (object.is_none()) throw nb::type_error("indices must not be None");
  const auto a = as_array(object, "indices", "of integers of shape (M, 3)");
  const nb::dlpack::dtype t = a.dtype();
  const bool integer = t.code == uint8_t(nb::dlpack::dtype_code::Int) ||
                       t.code == uint8_t(nb::dlpack::dtype_code::UInt);
  if (!integer || t.lanes != 1)
    throw nb::type_error(("indices must be an integer array, not " + dtype_text(t)).c_str());
  const bool shaped = (a.ndim() == 2 && a.shape(1) == 3) || (a.ndim() == 1 && a.shape(0) % 3 == 0);
  if (!shaped)
    throw nb::value_error(
        ("indices must have shape (M, 3) or (3M,), not " + shape_text(a)).c_str());
  check_contiguous(a, "indices");
  const size_t count = a.ndim() == 2 ? a.shape(0) * 3 : a.shape(0);
  std::vector<uint32_t> out(count);
  const auto* bytes = static_cast<const uint8_t*>(a.data());
  const bool is_signed = t.code == uint8_t(nb::dlpack::dtype_code::Int);
  for (size_t i = 0; i < count; ++i) {
    int64_t v = 0;
    switch (t.bits) {
      case 8:
        v = is_signed ? int64_t(reinterpret_cast<const int8_t*>(bytes)[i]) : bytes[i];
        break;
      case 16:
        v = is_signed ? int64_t(reinterpret_cast<const int16_t*>(bytes)[i])
                      : reinterpret_cast<const uint16_t*>(bytes)[i];
        break;
      case 32:
        v = is_signed ? int64_t(reinterpret_cast<const int32_t*>(bytes)[i])
                      : reinterpret_cast<const uint32_t*>(bytes)[i];
        break;
      default: {
        const uint64_t u = reinterpret_cast<const uint64_t*>(bytes)[i];
        v = is_signed || u <= uint64_t(INT64_MAX) ? int64_t(u) : INT64_MAX;
      }
    }
    if (v < 0 || v > int64_t(UINT32_MAX))
      throw nb::value_error(("indices: " + std::to_string(v) + " at position " + std::to_string(i) +
                             " is not a vertex index")
                                .c_str());
    out[i] = uint32_t(v);
  }
  return out;
}

// A 4×4 (or 3×3) float array of finite values, row-major, as doubles.
template <size_t N>
std::array<double, N * N> square_matrix(nb::handle object, const char* what) {
  const std::string expected = "(" + std::to_string(N) + ", " + std::to_string(N) + ")";
  const auto a = as_array(object, what, ("of shape " + expected).c_str());
  if (a.dtype() != nb::dtype<double>() && a.dtype() != nb::dtype<float>())
    throw nb::type_error(
        (std::string(what) + " must be float32 or float64, not " + dtype_text(a.dtype())).c_str());
  if (a.ndim() != 2 || a.shape(0) != N || a.shape(1) != N)
    throw nb::value_error(
        (std::string(what) + " must have shape " + expected + ", not " + shape_text(a)).c_str());
  std::array<double, N * N> m;
  const bool f64 = a.dtype() == nb::dtype<double>();
  for (size_t r = 0; r < N; ++r)
    for (size_t c = 0; c < N; ++c) {
      const int64_t offset = int64_t(r) * a.stride(0) + int64_t(c) * a.stride(1);
      m[r * N + c] = f64 ? static_cast<const double*>(a.data())[offset]
                         : static_cast<const float*>(a.data())[offset];
    }
  return m;
}

// Three floats in an array of any shape that holds three (t of [R|t]: (3,) or (3, 1)).
facet::Vec3d vector3(nb::handle object, const char* what) {
  const auto a = as_array(object, what, "of 3 values");
  if (a.dtype() != nb::dtype<double>() && a.dtype() != nb::dtype<float>())
    throw nb::type_error(
        (std::string(what) + " must be float32 or float64, not " + dtype_text(a.dtype())).c_str());
  if (a.size() != 3)
    throw nb::value_error(
        (std::string(what) + " must hold 3 values, not " + shape_text(a)).c_str());
  check_contiguous(a, what);
  facet::Vec3d v;
  for (int i = 0; i < 3; ++i)
    v[i] = a.dtype() == nb::dtype<double>() ? static_cast<const double*>(a.data())[i]
                                            : static_cast<const float*>(a.data())[i];
  return v;
}

// A sequence of three numbers.
template <typename T>
std::array<T, 3> triple(nb::handle object, const char* what) {
  std::vector<double> values;
  if (!nb::try_cast(object, values) || values.size() != 3)
    throw nb::type_error(
        (std::string(what) + " must be three numbers, not " + python_type_name(object) +
         (nb::isinstance<nb::sequence>(object) ? " of length " + std::to_string(nb::len(object))
                                               : ""))
            .c_str());
  for (double v : values)
    if (!std::isfinite(v)) throw nb::value_error((std::string(what) + " must be finite").c_str());
  return {T(values[0]), T(values[1]), T(values[2])};
}

// ---- Arrays out ----------------------------------------------------------------------------

// The numpy array over a vector facet filled, which it now owns: no copy is made.
template <typename T>
nb::object owned_array(std::vector<T>&& values, std::initializer_list<size_t> shape) {
  auto* owner = new std::vector<T>(std::move(values));
  nb::capsule release(owner, [](void* p) noexcept { delete static_cast<std::vector<T>*>(p); });
  return nb::cast(nb::ndarray<nb::numpy, T>(owner->data(), shape.size(), shape.begin(), release));
}

nb::object matrix_array(const double* values, size_t rows, size_t columns) {
  std::vector<double> copy(values, values + rows * columns);
  return owned_array(std::move(copy), {rows, columns});
}

// ---- Cameras -------------------------------------------------------------------------------

// facet.Camera: the facet::Camera that renders, the picture's size, and the pose and K exactly
// as given (or as computed, in double, for a look-at), which Camera.pose and Camera.K return.
struct PyCamera {
  facet::Camera camera;
  int width = 640, height = 480;
  facet::Mat4d pose{};
  bool has_k = false;
  facet::Mat3d k{};
};

void check_size(int width, int height) {
  if (width < 1 || height < 1)
    throw nb::value_error(("width and height must be >= 1, not " + std::to_string(width) + " and " +
                           std::to_string(height))
                              .c_str());
}

void set_depth_range(facet::Camera& camera, nb::handle near_plane, nb::handle far_plane) {
  if (near_plane.is_none() != far_plane.is_none())
    throw nb::value_error("give near and far together, or neither (fitted to the scene)");
  camera.fit_depth_range = near_plane.is_none();
  if (!camera.fit_depth_range) {
    camera.near_plane = nb::cast<float>(near_plane);
    camera.far_plane = nb::cast<float>(far_plane);
  }
}

// Fills K and checks the camera as a render would.
void finish_camera(PyCamera& c) {
  c.has_k = c.camera.projection == facet::Projection::kPerspective;
  if (c.has_k) c.k = facet::camera_intrinsics(c.camera, c.width, c.height);
  facet::Camera checked = c.camera;
  facet::check_camera(checked);
}

// A perspective (or, with ortho_height, orthographic) camera at `pose`: what look_at and
// from_pose share once each has its pose.
PyCamera camera_at_pose(const facet::Mat4d& pose, float fov_y, int width, int height,
                        nb::handle near_plane, nb::handle far_plane, nb::handle ortho_height) {
  check_size(width, height);
  PyCamera c;
  c.width = width;
  c.height = height;
  c.pose = pose;
  c.camera = facet::camera_from_pose(c.pose);
  c.camera.fov_y_degrees = fov_y;
  if (!ortho_height.is_none()) {
    c.camera.projection = facet::Projection::kOrthographic;
    c.camera.ortho_height = nb::cast<float>(ortho_height);
  }
  set_depth_range(c.camera, near_plane, far_plane);
  finish_camera(c);
  return c;
}

PyCamera camera_look_at(nb::handle position, nb::handle target, nb::handle up, float fov_y,
                        int width, int height, nb::handle near_plane, nb::handle far_plane,
                        nb::handle ortho_height) {
  const facet::Mat4d pose =
      facet::look_at_pose(triple<double>(position, "position"), triple<double>(target, "target"),
                          triple<double>(up, "up"));
  return camera_at_pose(pose, fov_y, width, height, near_plane, far_plane, ortho_height);
}

PyCamera camera_from_pose(nb::handle pose, float fov_y, int width, int height,
                          nb::handle near_plane, nb::handle far_plane, nb::handle ortho_height) {
  return camera_at_pose(square_matrix<4>(pose, "pose"), fov_y, width, height, near_plane, far_plane,
                        ortho_height);
}

PyCamera camera_from_opencv(nb::handle K, nb::handle R, nb::handle t, int width, int height,
                            nb::handle near_plane, nb::handle far_plane) {
  check_size(width, height);
  PyCamera c;
  c.width = width;
  c.height = height;
  const facet::Mat3d k = square_matrix<3>(K, "K"), r = square_matrix<3>(R, "R");
  const facet::Vec3d translation = vector3(t, "t");
  c.pose = facet::pose_from_opencv(r, translation);
  c.camera = facet::camera_from_pose(c.pose, {}, "R");
  facet::set_intrinsics(c.camera, k);
  set_depth_range(c.camera, near_plane, far_plane);
  finish_camera(c);
  return c;
}

// ---- Scenes --------------------------------------------------------------------------------

facet::Limits limits_from(const nb::kwargs& kwargs) {
  facet::Limits limits = facet::Limits::for_this_process();
  for (auto [key, value] : kwargs) {
    const std::string name = nb::cast<std::string>(key);
    auto set = [&](auto& field) {
      using T = std::decay_t<decltype(field)>;
      field = nb::cast<T>(value);
    };
    if (name == "max_file_bytes")
      set(limits.max_file_bytes);
    else if (name == "max_triangles")
      set(limits.max_triangles);
    else if (name == "max_texture_dimension")
      set(limits.max_texture_dimension);
    else if (name == "max_texture_bytes_total")
      set(limits.max_texture_bytes_total);
    else if (name == "max_output_dimension")
      set(limits.max_output_dimension);
    else if (name == "max_samples_per_pixel")
      set(limits.max_samples_per_pixel);
    else if (name == "max_frame_bytes")
      set(limits.max_frame_bytes);
    else if (name == "max_json_values")
      set(limits.max_json_values);
    else if (name == "max_materials")
      set(limits.max_materials);
    else
      throw nb::type_error(
          ("Scene.load() got an unexpected keyword argument '" + name + "'").c_str());
  }
  return limits;
}

// A str or an os.PathLike (pathlib.Path) as os.fspath gives it.
std::string file_path(nb::handle path, const char* what) {
  if (!nb::isinstance<nb::str>(path) && !nb::hasattr(path, "__fspath__"))
    throw nb::type_error(
        (std::string(what) + " must be a str or a path, not " + python_type_name(path)).c_str());
  nb::object text = nb::module_::import_("os").attr("fspath")(path);
  if (!nb::isinstance<nb::str>(text))
    throw nb::type_error((std::string(what) + " must be a str or a path, not bytes").c_str());
  return nb::cast<std::string>(text);
}

facet::Scene scene_load(nb::handle path_object, nb::handle sandbox, bool strict,
                        const std::string& up_axis, const nb::kwargs& limits) {
  const std::string path = file_path(path_object, "path");
  facet::LoadOptions options;
  options.limits = limits_from(limits);
  if (!sandbox.is_none()) options.limits.sandbox = file_path(sandbox, "sandbox");
  options.strict = strict;
  options.up_axis = facet::parse_enum<facet::Axis>(up_axis, "up_axis");
  nb::gil_scoped_release released;
  return facet::Scene::load(path, options);
}

int scene_add_mesh(facet::Scene& scene, nb::handle positions, nb::handle indices,
                   nb::handle normals, nb::handle uvs, nb::handle colors, nb::handle material,
                   nb::handle transform) {
  const std::vector<float> p = float_rows(positions, "positions", 3);
  const size_t vertices = p.size() / 3;
  auto same_count = [&](const std::vector<float>& values, const char* what, size_t columns) {
    if (!values.empty() && values.size() / columns != vertices)
      throw nb::value_error((std::string(what) + " has " + std::to_string(values.size() / columns) +
                             " rows, but positions has " + std::to_string(vertices))
                                .c_str());
  };
  const std::vector<float> n = float_rows(normals, "normals", 3, true);
  const std::vector<float> uv = float_rows(uvs, "uvs", 2, true);
  const std::vector<float> colour = float_rows(colors, "colors", 3, true);
  same_count(n, "normals", 3);
  same_count(uv, "uvs", 2);
  same_count(colour, "colors", 3);
  const std::vector<uint32_t> index = triangle_indices(indices);
  int material_id = -1;
  if (!material.is_none()) {
    if (!nb::isinstance<nb::int_>(material) || nb::isinstance<nb::bool_>(material))
      throw nb::type_error(("material must be a material id (an int from Scene.add_material), "
                            "not " +
                            python_type_name(material))
                               .c_str());
    material_id = nb::cast<int>(material);
  }
  facet::Mat4d model = facet::kIdentity4;
  if (!transform.is_none()) model = square_matrix<4>(transform, "transform");
  facet::MeshArrays arrays;
  arrays.positions = p.data();
  arrays.vertex_count = vertices;
  arrays.indices = index.data();
  arrays.triangle_count = index.size() / 3;
  arrays.normals = n.empty() ? nullptr : n.data();
  arrays.uvs = uv.empty() ? nullptr : uv.data();
  arrays.colors = colour.empty() ? nullptr : colour.data();
  nb::gil_scoped_release released;
  return scene.add_mesh(arrays, material_id, model);
}

int scene_add_texture(facet::Scene& scene, nb::handle image, bool srgb) {
  const auto a = as_array(image, "image", "of shape (H, W) or (H, W, C)");
  const bool u8 = a.dtype() == nb::dtype<uint8_t>(), f32 = a.dtype() == nb::dtype<float>();
  if (!u8 && !f32)
    throw nb::type_error(("image must be uint8 or float32, not " + dtype_text(a.dtype())).c_str());
  if (!(a.ndim() == 2 || (a.ndim() == 3 && a.shape(2) >= 1 && a.shape(2) <= 4)))
    throw nb::value_error(
        ("image must have shape (H, W) or (H, W, C) with C 1 to 4, not " + shape_text(a)).c_str());
  check_contiguous(a, "image");
  facet::TextureArrays t;
  t.height = int(a.shape(0));
  t.width = int(a.shape(1));
  t.channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
  t.srgb = srgb;
  if (u8) t.pixels8 = static_cast<const uint8_t*>(a.data());
  if (f32) t.pixels_float = static_cast<const float*>(a.data());
  return scene.add_texture(t);
}

int scene_add_material(facet::Scene& scene, nb::handle kd, nb::handle ks, float ns, nb::handle ke,
                       float d, int map_kd, int map_ks, int map_ke, int map_d, int map_normal,
                       bool alpha_test) {
  facet::MaterialParams m;
  m.kd = triple<float>(kd, "kd");
  m.ks = triple<float>(ks, "ks");
  m.ke = triple<float>(ke, "ke");
  m.ns = ns;
  m.d = d;
  m.map_kd = map_kd;
  m.map_ks = map_ks;
  m.map_ke = map_ke;
  m.map_d = map_d;
  m.map_normal = map_normal;
  m.alpha_test = alpha_test;
  return scene.add_material(m);
}

facet::LightParams light_params(const std::string& type, nb::handle position, nb::handle direction,
                                nb::handle color, float power, float irradiance, float inner_angle,
                                float outer_angle) {
  facet::LightParams p;
  if (type == "point")
    p.kind = facet::LightKind::kPoint;
  else if (type == "spot")
    p.kind = facet::LightKind::kSpot;
  else if (type == "directional")
    p.kind = facet::LightKind::kDirectional;
  else
    throw nb::value_error(
        ("type must be \"point\", \"spot\" or \"directional\", not \"" + type + "\"").c_str());
  p.position = triple<float>(position, "position");
  p.direction = triple<float>(direction, "direction");
  p.color = triple<float>(color, "color");
  p.power = power;
  p.irradiance = irradiance;
  p.inner_angle = inner_angle;
  p.outer_angle = outer_angle;
  return p;
}

PyCamera scene_camera(const facet::Scene& scene) {
  PyCamera c;
  c.camera = scene.camera();
  c.width = scene.options().width;
  c.height = scene.options().height;
  c.pose = facet::camera_pose(c.camera);
  finish_camera(c);
  return c;
}

nb::dict scene_info(const facet::Scene& scene) {
  const facet::SceneInfo info = scene.info();
  nb::dict d;
  d["triangles"] = info.triangles;
  d["vertices"] = info.vertices;
  d["objects"] = info.objects;
  d["materials"] = info.materials;
  nb::list textures;
  for (const auto& t : info.textures) {
    nb::dict entry;
    entry["path"] = t.path;
    entry["width"] = t.width;
    entry["height"] = t.height;
    textures.append(entry);
  }
  d["textures"] = textures;
  d["bounds_min"] = nb::make_tuple(info.bounds_min[0], info.bounds_min[1], info.bounds_min[2]);
  d["bounds_max"] = nb::make_tuple(info.bounds_max[0], info.bounds_max[1], info.bounds_max[2]);
  d["warnings"] = info.warnings;
  d["files"] = info.files;
  return d;
}

// ---- Rendering -----------------------------------------------------------------------------

uint32_t aov_bits(nb::handle aovs, std::vector<facet::Aov>& order) {
  if (nb::isinstance<nb::str>(aovs))
    throw nb::type_error("aovs must be a sequence of names, like (\"color\", \"depth\")");
  std::vector<std::string> names;
  if (!nb::try_cast(aovs, names))
    throw nb::type_error(
        ("aovs must be a sequence of names, not " + python_type_name(aovs)).c_str());
  if (names.empty()) throw nb::value_error("aovs must name at least one output");
  uint32_t bits = 0;
  order.clear();
  for (const std::string& name : names) {
    facet::Aov aov{};
    bool known = false;
    for (size_t i = 0; i < facet::EnumNames<facet::Aov>::kNames.size(); ++i)
      if (facet::EnumNames<facet::Aov>::kNames[i] == name) {
        aov = facet::Aov(i);
        known = true;
      }
    if (!known)
      throw nb::value_error(
          ("unknown AOV \"" + name + "\" (one of " + facet::enum_name_list<facet::Aov>() + ")")
              .c_str());
    if (!(bits & facet::aov_bit(aov))) order.push_back(aov);
    bits |= facet::aov_bit(aov);
  }
  return bits;
}

template <typename Enum>
Enum enum_option(nb::handle value, const char* name) {
  if (!nb::isinstance<nb::str>(value))
    throw nb::type_error((std::string(name) + " must be one of " + facet::enum_name_list<Enum>() +
                          ", not " + python_type_name(value))
                             .c_str());
  return facet::parse_enum<Enum>(nb::cast<std::string>(value), name);
}

int int_option(nb::handle value, const char* name) {
  if (!nb::isinstance<nb::int_>(value) || nb::isinstance<nb::bool_>(value))
    throw nb::type_error(
        (std::string(name) + " must be an int, not " + python_type_name(value)).c_str());
  return nb::cast<int>(value);
}

// The render options of SPEC §3's "render" block (and "image"'s background) as keywords.
void apply_options(facet::RenderOptions& o, const nb::kwargs& kwargs) {
  for (auto [key, value] : kwargs) {
    const std::string name = nb::cast<std::string>(key);
    if (name == "msaa")
      o.msaa = int_option(value, "msaa");
    else if (name == "ssaa")
      o.ssaa = int_option(value, "ssaa");
    else if (name == "anisotropy")
      o.anisotropy = int_option(value, "anisotropy");
    else if (name == "shadow_map_size")
      o.shadow_map_size = int_option(value, "shadow_map_size");
    else if (name == "filter")
      o.filter = enum_option<facet::TextureFilter>(value, "filter");
    else if (name == "shadows")
      o.shadows = enum_option<facet::ShadowMode>(value, "shadows");
    else if (name == "cull")
      o.cull = enum_option<facet::CullMode>(value, "cull");
    else if (name == "backend")
      o.backend = enum_option<facet::Backend>(value, "backend");
    else if (name == "light_rig")
      o.light_rig = enum_option<facet::LightRig>(value, "light_rig");
    else if (name == "exposure")
      o.exposure = nb::cast<float>(value);
    else if (name == "cache_shadows")
      o.cache_shadows = nb::cast<bool>(value);
    else if (name == "background") {
      if (nb::isinstance<nb::str>(value)) {
        if (nb::cast<std::string>(value) != "transparent")
          throw nb::value_error("background must be (r, g, b) or \"transparent\"");
        o.transparent_background = true;
      } else {
        o.background = triple<float>(value, "background");
        o.transparent_background = false;
      }
    } else {
      throw nb::type_error(("render() got an unexpected keyword argument '" + name + "'").c_str());
    }
  }
}

nb::dict frame_dict(facet::Framebuffer&& f, const std::vector<facet::Aov>& aovs) {
  const size_t h = size_t(f.height), w = size_t(f.width);
  nb::dict d;
  for (facet::Aov aov : aovs)
    d[facet::EnumNames<facet::Aov>::kNames[size_t(aov)].data()] =
        facet::visit_output(f, aov, [&](auto& buffer, int channels) {
          return channels == 1 ? owned_array(std::move(buffer), {h, w})
                               : owned_array(std::move(buffer), {h, w, size_t(channels)});
        });
  return d;
}

// facet.Renderer: one facet::Renderer (its working memory and shadow maps kept between frames),
// used by one render at a time.
struct PyRenderer {
  explicit PyRenderer(int threads) : threads(threads) {
    if (threads < 0) throw nb::value_error("threads must be >= 0 (0: every core)");
  }
  facet::Renderer renderer;
  int threads;
  std::mutex busy;
  uintptr_t last_color_address = 0;  // where the last frame's colour was rendered (tests)
  std::vector<std::string> last_warnings;

  // Renders `scene` through each camera, the GIL released for the frames, and returns their
  // outputs.
  std::vector<nb::dict> render(const facet::Scene& scene,
                               const std::vector<const PyCamera*>& cameras, nb::handle aovs,
                               const nb::kwargs& kwargs) {
    std::vector<facet::Aov> order;
    facet::RenderOptions options = scene.options();
    options.aovs = aov_bits(aovs, order);
    options.threads = threads;
    apply_options(options, kwargs);
    std::vector<nb::dict> results;
    for (const PyCamera* camera : cameras) {
      facet::RenderOptions frame_options = options;
      frame_options.width = camera ? camera->width : scene.options().width;
      frame_options.height = camera ? camera->height : scene.options().height;
      facet::Framebuffer frame;
      {
        nb::gil_scoped_release released;
        std::lock_guard<std::mutex> lock(busy);
        const facet::FrameStats stats =
            renderer.render(scene, camera ? camera->camera : scene.camera(), frame_options, frame);
        last_warnings = stats.warnings;
      }
      last_color_address = reinterpret_cast<uintptr_t>(frame.rgba8.data());
      results.push_back(frame_dict(std::move(frame), order));
    }
    return results;
  }
};

// facet.write_png: colour (uint8, (H, W), (H, W, 3) or (H, W, 4)) as 8-bit RGBA, ids (int32
// (H, W)) as 16-bit grey holding id + 1; written through a temporary file and a rename.
void write_png(nb::handle path, nb::handle image) {
  const std::string file = file_path(path, "path");
  const auto a = as_array(image, "image", "of uint8 colour or int32 ids");
  check_contiguous(a, "image");
  if (a.dtype() == nb::dtype<int32_t>() && a.ndim() == 2) {
    const int32_t* ids = static_cast<const int32_t*>(a.data());
    nb::gil_scoped_release released;
    facet::write_id_png(file, int(a.shape(1)), int(a.shape(0)), ids);
    return;
  }
  if (a.dtype() != nb::dtype<uint8_t>())
    throw nb::type_error(
        ("image must be uint8 colour or int32 ids, not " + dtype_text(a.dtype())).c_str());
  const int channels = a.ndim() == 3 ? int(a.shape(2)) : 1;
  if ((a.ndim() != 2 && a.ndim() != 3) || channels == 2 || channels > 4)
    throw nb::value_error(
        ("image must have shape (H, W), (H, W, 3) or (H, W, 4), not " + shape_text(a)).c_str());
  const size_t pixels = a.shape(0) * a.shape(1);
  const auto* in = static_cast<const uint8_t*>(a.data());
  std::vector<uint8_t> rgba(pixels * 4, 255);
  for (size_t p = 0; p < pixels; ++p)
    for (int c = 0; c < (channels == 4 ? 4 : 3); ++c)
      rgba[p * 4 + c] = in[p * channels + (channels == 1 ? 0 : c)];
  nb::gil_scoped_release released;
  facet::write_png_rgba(file, int(a.shape(1)), int(a.shape(0)), rgba.data());
}

}  // namespace

NB_MODULE(_facet, m) {
  m.doc() = "facet: a software rasterizer (SPEC §10). See help(facet).";
  m.attr("__version__") = facet::version();

  g_input_error = nb::borrow(PyErr_NewExceptionWithDoc(
      "facet.InputError",
      "Bad or over-limit input: a file (.file, .line) or data given from Python (NaN, an index "
      "out of range). str() is facet's one-line message, \"FILE:LINE: what is wrong\".",
      PyExc_Exception, nullptr));
  g_limit_error = nb::borrow(PyErr_NewExceptionWithDoc(
      "facet.LimitError", "Input over one of facet's limits, or outside the sandbox.",
      g_input_error.ptr(), nullptr));
  m.attr("InputError") = g_input_error;
  m.attr("LimitError") = g_limit_error;
  nb::register_exception_translator([](const std::exception_ptr& p, void*) {
    auto raise = [](const nb::object& type, const facet::InputError& e) {
      nb::object error = type(e.what());
      error.attr("file") = e.file().empty() ? nb::none() : nb::cast(e.file());
      error.attr("line") = e.line() > 0 ? nb::cast(e.line()) : nb::none();
      PyErr_SetObject(type.ptr(), error.ptr());
    };
    try {
      std::rethrow_exception(p);
    } catch (const facet::LimitError& e) {
      raise(g_limit_error, e);
    } catch (const facet::InputError& e) {
      raise(g_input_error, e);
    }
  });

  nb::class_<PyCamera>(m, "Camera",
                       "A camera and the size of its picture. Make one with Camera.look_at, "
                       "Camera.from_pose or Camera.from_opencv; each reports K and pose.")
      .def_static("look_at", &camera_look_at, "position"_a, "target"_a,
                  "up"_a = nb::make_tuple(0, 1, 0), "fov_y"_a = 60.0f, "width"_a = 640,
                  "height"_a = 480, "near"_a = nb::none(), "far"_a = nb::none(),
                  "ortho_height"_a = nb::none(),
                  "A camera at `position` looking at `target`, `up` toward the top of the "
                  "picture; vertical field of view `fov_y` degrees (or orthographic, showing "
                  "`ortho_height`). near/far None: fitted to the scene's bounds every frame.")
      .def_static("from_pose", &camera_from_pose, "pose"_a, "fov_y"_a = 60.0f, "width"_a = 640,
                  "height"_a = 480, "near"_a = nb::none(), "far"_a = nb::none(),
                  "ortho_height"_a = nb::none(),
                  "A camera from a 4×4 camera-to-world pose in OpenGL's axes (x right, y up, "
                  "looking down -z).")
      .def_static("from_opencv", &camera_from_opencv, "K"_a, "R"_a, "t"_a, "width"_a, "height"_a,
                  "near"_a = nb::none(), "far"_a = nb::none(),
                  "A camera from OpenCV intrinsics K (pixel centres at integers, so a centred "
                  "camera has cx = (width - 1) / 2) and extrinsics [R|t] (world to camera; x "
                  "right, y down, z forward).")
      .def_prop_ro(
          "K",
          [](const PyCamera& c) -> nb::object {
            return c.has_k ? matrix_array(c.k.data(), 3, 3) : nb::none();
          },
          "OpenCV's 3×3 intrinsics for this camera's picture; None for an orthographic one.")
      .def_prop_ro(
          "pose", [](const PyCamera& c) { return matrix_array(c.pose.data(), 4, 4); },
          "The 4×4 camera-to-world pose in OpenGL's axes (x right, y up, looking down -z).")
      .def_prop_ro(
          "opencv_pose",
          [](const PyCamera& c) {
            facet::Mat3d r;
            facet::Vec3d t;
            facet::opencv_from_pose(c.pose, r, t);
            return nb::make_tuple(matrix_array(r.data(), 3, 3), matrix_array(t.data(), 3, 1));
          },
          "(R, t): OpenCV's world-to-camera extrinsics, t as a 3×1 column.")
      .def_ro("width", &PyCamera::width)
      .def_ro("height", &PyCamera::height)
      .def_prop_ro(
          "near",
          [](const PyCamera& c) -> nb::object {
            return c.camera.fit_depth_range ? nb::none() : nb::cast(c.camera.near_plane);
          },
          "The near plane; None when fitted to the scene every frame.")
      .def_prop_ro("far",
                   [](const PyCamera& c) -> nb::object {
                     return c.camera.fit_depth_range ? nb::none() : nb::cast(c.camera.far_plane);
                   })
      .def("__repr__", [](const PyCamera& c) {
        const facet::Mat4d& p = c.pose;
        return "facet.Camera(" + std::to_string(c.width) + "x" + std::to_string(c.height) +
               ", at (" + std::to_string(p[3]) + ", " + std::to_string(p[7]) + ", " +
               std::to_string(p[11]) + "))";
      });

  nb::class_<facet::Scene>(m, "Scene",
                           "Geometry, materials, textures, lights and a camera: loaded from a "
                           "file (Scene.load) or built from numpy arrays.")
      .def(nb::init<>(), "An empty scene: no objects, no lights (SPEC §3's defaults).")
      .def_static("load", &scene_load, "path"_a, "sandbox"_a = nb::none(), "strict"_a = false,
                  "up_axis"_a = "+Y", "limits"_a,
                  "Loads a .json scene or a model (.obj, .ply, .stl). A bare model gets a camera "
                  "framing it and the studio light rig. `sandbox`: a folder every file read must "
                  "be in. Keyword limits as facet::Limits (max_triangles=…, …). Raises "
                  "facet.InputError.")
      .def_static(
          "demo", [] { return facet::Scene::demo(); }, "The built-in demo scene.")
      .def("add_mesh", &scene_add_mesh, "positions"_a, "indices"_a, "normals"_a = nb::none(),
           "uvs"_a = nb::none(), "colors"_a = nb::none(), "material"_a = nb::none(),
           "transform"_a = nb::none(),
           "Adds a triangle mesh: positions (N, 3) and indices (M, 3) (counter-clockwise is the "
           "front), optional normals (N, 3; else flat), uvs (N, 2; v up), linear colors (N, 3), "
           "a material id and a 4×4 object-to-world transform. Returns the object id.")
      .def("add_texture", &scene_add_texture, "image"_a, "srgb"_a = true,
           "Adds an image, uint8 or float32 of shape (H, W) or (H, W, C), rows top first; srgb "
           "for colour maps, False for data (normal, alpha). Returns the texture id.")
      .def("add_material", &scene_add_material, "kd"_a = nb::make_tuple(0.8, 0.8, 0.8),
           "ks"_a = nb::make_tuple(0, 0, 0), "ns"_a = 1.0f, "ke"_a = nb::make_tuple(0, 0, 0),
           "d"_a = 1.0f, "map_kd"_a = -1, "map_ks"_a = -1, "map_ke"_a = -1, "map_d"_a = -1,
           "map_normal"_a = -1, "alpha_test"_a = false,
           "Adds a Blinn-Phong material (SPEC §5; colours linear, maps are texture ids). "
           "Returns the material id.")
      .def(
          "add_light",
          [](facet::Scene& s, const std::string& type, nb::handle position, nb::handle direction,
             nb::handle color, float power, float irradiance, float inner, float outer) {
            return s.add_light(
                light_params(type, position, direction, color, power, irradiance, inner, outer));
          },
          "type"_a = "point", "position"_a = nb::make_tuple(0, 0, 0),
          "direction"_a = nb::make_tuple(0, -1, 0), "color"_a = nb::make_tuple(1, 1, 1),
          "power"_a = 100.0f, "irradiance"_a = 1.0f, "inner_angle"_a = 20.0f,
          "outer_angle"_a = 30.0f,
          "Adds a light (SPEC §3): point and spot lights have a power in watts, directional "
          "ones an irradiance. Returns its index.")
      .def(
          "set_light",
          [](facet::Scene& s, int light, const std::string& type, nb::handle position,
             nb::handle direction, nb::handle color, float power, float irradiance, float inner,
             float outer) {
            s.set_light(light, light_params(type, position, direction, color, power, irradiance,
                                            inner, outer));
          },
          "light"_a, "type"_a = "point", "position"_a = nb::make_tuple(0, 0, 0),
          "direction"_a = nb::make_tuple(0, -1, 0), "color"_a = nb::make_tuple(1, 1, 1),
          "power"_a = 100.0f, "irradiance"_a = 1.0f, "inner_angle"_a = 20.0f,
          "outer_angle"_a = 30.0f, "Replaces light `light`.")
      .def(
          "set_transform",
          [](facet::Scene& s, int object, nb::handle m) {
            s.set_transform(object, square_matrix<4>(m, "transform"));
          },
          "object"_a, "transform"_a, "Moves an object: its 4×4 object-to-world transform.")
      .def(
          "transform",
          [](const facet::Scene& s, int object) {
            const facet::Mat4d m = s.transform(object);
            return matrix_array(m.data(), 4, 4);
          },
          "object"_a, "An object's 4×4 object-to-world transform.")
      .def("set_visible", &facet::Scene::set_visible, "object"_a, "visible"_a,
           "Shows or hides an object (hidden ones cast no shadow; ids stay).")
      .def("visible", &facet::Scene::visible, "object"_a)
      .def_prop_ro("object_count", &facet::Scene::object_count)
      .def_prop_ro("light_count", &facet::Scene::light_count)
      .def_prop_ro("material_count", &facet::Scene::material_count)
      .def_prop_rw(
          "camera", &scene_camera,
          [](facet::Scene& s, const PyCamera& c) {
            s.camera() = c.camera;
            s.options().width = c.width;
            s.options().height = c.height;
          },
          "The scene's camera: the file's, or the one framing a bare model.")
      .def_prop_ro("info", &scene_info,
                   "Triangles, vertices, objects, materials, textures, bounds, warnings and "
                   "files read, as `facet info` prints them.");

  nb::class_<PyRenderer>(m, "Renderer",
                         "Renders scenes on `threads` CPU threads (0: every core), keeping its "
                         "working memory between frames. One render at a time.")
      .def(nb::init<int>(), "threads"_a = 0)
      .def(
          "render",
          [](PyRenderer& r, const facet::Scene& scene, const PyCamera* camera, nb::handle aovs,
             const nb::kwargs& kwargs) { return r.render(scene, {camera}, aovs, kwargs)[0]; },
          "scene"_a, "camera"_a = nb::none(), "aovs"_a = nb::make_tuple("color"), "options"_a,
          "Renders `scene` through `camera` (None: the scene's) and returns a dict of numpy "
          "arrays, one per name in `aovs`: color (H, W, 4) uint8 sRGB, linear (H, W, 3), depth "
          "(H, W) distance along the camera axis (+inf where nothing), window_depth, normal "
          "(H, W, 3) world-space, object_id, material_id, triangle_id (H, W) int32 (-1 where "
          "nothing), uv (H, W, 2). Keyword options as a scene's \"render\" block: msaa, ssaa, "
          "filter, anisotropy, shadows, shadow_map_size, cull, exposure, background, light_rig, "
          "backend. The arrays are facet's own buffers; the GIL is released while rendering.")
      .def(
          "render_many",
          [](PyRenderer& r, const facet::Scene& scene, const std::vector<const PyCamera*>& cameras,
             nb::handle aovs, const nb::kwargs& kwargs) {
            for (const PyCamera* c : cameras)
              if (!c) throw nb::type_error("cameras must be facet.Camera objects, not None");
            return r.render(scene, cameras, aovs, kwargs);
          },
          "scene"_a, "cameras"_a, "aovs"_a = nb::make_tuple("color"), "options"_a,
          "render() for each camera of `cameras`, the scene prepared once: a list of dicts.")
      .def_ro("threads", &PyRenderer::threads)
      .def_ro("last_warnings", &PyRenderer::last_warnings,
              "The warnings of the last frame (nothing visible, no light).")
      .def_ro("_last_color_address", &PyRenderer::last_color_address,
              "Where the last frame's colour buffer is: the address its numpy array shares.");

  m.def("simd_target", &facet::simd_target, "The SIMD target the kernels use on this CPU.");
  m.def("write_png", &write_png, "path"_a, "image"_a,
        "Writes a PNG: uint8 colour ((H, W), (H, W, 3), (H, W, 4)) as 8-bit RGBA, or int32 ids "
        "(H, W) as 16-bit grey holding id + 1 (0: nothing). Through a temporary file and a "
        "rename: never half-written.");
}
