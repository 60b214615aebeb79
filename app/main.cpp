// The facet command line (SPEC §2): render, view, info, bench. Built only on the public API.
// Exit codes: 0 success; 2 bad usage or bad input ("error: FILE[:LINE]: ..."); 1 anything else.
#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <charconv>
#include <cinttypes>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "facet/facet.h"
#include "facet/image_file.h"
#if FACET_HAVE_VIEWER
#include "facet/viewer.h"
#endif

namespace {

constexpr const char* kDemoInput = "demo";

// Options shared by render and bench: each overrides the scene file when given.
struct RenderFlags {
  std::string input;
  std::optional<std::string> size, filter, shadows, cull, backend, camera_pos, look_at, up,
      background, light_rig, up_axis;
  std::optional<int> msaa, ssaa, anisotropy, shadow_map_size, threads;
  std::optional<float> fov, exposure, azimuth, elevation, distance, near_plane, far_plane, ortho;
  std::string map_kd, map_normal;
  bool strict = false;
  bool cache_shadows = false;
  // SPEC §2's defaults, lowered to the memory this process may use; each --max-* flag replaces
  // its own.
  facet::Limits limits = facet::Limits::for_this_process();
};

// A whole number of text, all of it, that fits `T`: no sign for an unsigned T, no wrap-around
// (sscanf's %d and CLI11's unsigned conversion take "-1" and 2^64 + 1 as huge or small values).
template <typename T>
std::optional<T> parse_whole(std::string_view text) {
  T value{};
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  if (error != std::errc() || stop != end) return std::nullopt;
  return value;
}

// A byte or count limit (--max-*): a whole number 0..2^64-1, refused as a usage error otherwise.
void add_limit_option(CLI::App& app, const char* name, uint64_t& limit, const char* help) {
  app.add_option_function<std::string>(
         name,
         [&limit, name](const std::string& text) {
           const std::optional<uint64_t> value = parse_whole<uint64_t>(text);
           if (!value)
             throw CLI::ValidationError(
                 name,
                 fmt::format("must be a whole number in 0..{}, not \"{}\"", UINT64_MAX, text));
           limit = *value;
         },
         help)
      ->type_name("UINT")
      ->default_str(std::to_string(limit));
}

void add_render_flags(CLI::App& app, RenderFlags& f) {
  app.add_option("INPUT", f.input,
                 "scene (.json), model (.obj, .ply, .stl), or \"demo\" for the built-in scene")
      ->required();
  app.add_option("--size", f.size, "image size WxH");
  app.add_option("--msaa", f.msaa, "MSAA samples per pixel: 1, 2, 4 or 8");
  app.add_option("--ssaa", f.ssaa, "supersampling: N×N shaded samples per pixel");
  app.add_option("--filter", f.filter,
                 "texture filter: " + facet::enum_name_list<facet::TextureFilter>());
  app.add_option("--anisotropy", f.anisotropy,
                 "maximum anisotropy for the anisotropic filter (1..16)");
  app.add_option("--shadows", f.shadows, "shadows: " + facet::enum_name_list<facet::ShadowMode>());
  app.add_option("--shadow-map-size", f.shadow_map_size, "shadow map size in texels");
  app.add_option("--cull", f.cull, "face culling: " + facet::enum_name_list<facet::CullMode>());
  app.add_option("--threads", f.threads, "worker threads (0 = all cores)");
  app.add_option("--backend", f.backend, "renderer: " + facet::enum_name_list<facet::Backend>());
  app.add_option("--camera-pos", f.camera_pos, "camera position x,y,z");
  app.add_option("--look-at", f.look_at, "camera target x,y,z");
  app.add_option("--up", f.up, "camera up vector x,y,z");
  app.add_option("--fov", f.fov, "vertical field of view in degrees (re-frames a bare model)");
  app.add_option("--azimuth", f.azimuth,
                 "orbit the scene's centre: degrees about +Y, 0 looking down -Z (default 0)");
  app.add_option("--elevation", f.elevation,
                 "orbit the scene's centre: degrees above the horizon (default 20)");
  app.add_option("--distance", f.distance,
                 "orbit the scene's centre at this distance (default: the nearest that frames it)");
  app.add_option("--near", f.near_plane, "near clip plane (a bare model's is fitted to it)");
  app.add_option("--far", f.far_plane, "far clip plane (a bare model's is fitted to it)");
  app.add_option("--ortho", f.ortho, "orthographic camera showing this height");
  app.add_option(
      "--up-axis", f.up_axis,
      "the bare model's up axis, turned upright: " + facet::enum_name_list<facet::Axis>());
  app.add_option("--background", f.background, "background: R,G,B (linear) or transparent");
  app.add_option("--light-rig", f.light_rig,
                 "lights that move with the camera: " + facet::enum_name_list<facet::LightRig>() +
                     " (bare models: studio; scene files: none, their own lights kept)");
  app.add_option("--map-kd", f.map_kd, "bare model: diffuse texture for every material");
  app.add_option("--map-normal", f.map_normal,
                 "bare model: tangent-space normal map for every material");
  app.add_option("--exposure", f.exposure, "exposure multiplier before the sRGB encode");
  app.add_flag("--strict", f.strict, "treat every warning as an error (exit 2)");
  app.add_flag(
      "--cache-shadows", f.cache_shadows,
      "reuse shadow maps while lights and geometry stay put (bench: not rebuilt per frame)");
  add_limit_option(app, "--max-file-size", f.limits.max_file_bytes, "limit: bytes per input file");
  add_limit_option(app, "--max-triangles", f.limits.max_triangles, "limit: triangles in the scene");
  app.add_option("--max-texture-size", f.limits.max_texture_dimension,
                 "limit: texture width or height")
      ->check(CLI::Range(1, 65535))  // at most 16 mip levels (shading/sampling.h)
      ->capture_default_str();
  add_limit_option(app, "--max-texture-memory", f.limits.max_texture_bytes_total,
                   "limit: bytes of decoded textures in total");
  app.add_option("--max-image-size", f.limits.max_output_dimension, "limit: output width or height")
      ->capture_default_str();
  app.add_option("--max-samples", f.limits.max_samples_per_pixel,
                 "limit: samples per pixel (msaa × ssaa²)")
      ->capture_default_str();
  add_limit_option(app, "--max-memory", f.limits.max_frame_bytes,
                   "limit: bytes of frame memory (sample buffers, outputs, shadow maps)");
  app.add_option("--sandbox", f.limits.sandbox,
                 "read files (scene, models, MTL, textures) only from inside this folder");
}

facet::Vec3 parse_vec3(const std::string& text, const char* flag) {
  facet::Vec3 v;
  char extra;
  if (std::sscanf(text.c_str(), "%f,%f,%f%c", &v[0], &v[1], &v[2], &extra) != 3)
    throw facet::InputError(std::string(flag) + " expects x,y,z, not \"" + text + "\"");
  return v;
}

// The camera flags as messages name them, the scene's own key for what no flag gave.
facet::CameraNames camera_flag_names(const RenderFlags& f) {
  facet::CameraNames names;
  if (f.camera_pos || f.azimuth || f.elevation || f.distance) names.position = "--camera-pos";
  if (f.look_at) names.look_at = "--look-at";
  if (f.up) names.up = "--up";
  if (f.fov) names.fov_y = "--fov";
  if (f.ortho) names.ortho_height = "--ortho";
  if (f.near_plane) names.near_plane = "--near";
  if (f.far_plane) names.far_plane = "--far";
  return names;
}

// The camera of SPEC §2's flags: an orbit about the scene's centre, or a position and target;
// a bare model's automatic camera is framed again when the picture's shape or field changes.
void apply_camera_flags(const RenderFlags& f, facet::Scene& scene) {
  facet::Camera& c = scene.camera();
  const bool orbit = f.azimuth || f.elevation || f.distance;
  const bool placed = f.camera_pos || f.look_at;
  if (orbit && placed)
    throw facet::InputError(
        "--azimuth, --elevation and --distance orbit the scene's centre: give them or "
        "--camera-pos/--look-at, not both");
  for (const auto& [flag, value] :
       {std::pair{"--azimuth", f.azimuth}, std::pair{"--elevation", f.elevation}})
    if (value && !std::isfinite(*value))
      throw facet::InputError(fmt::format("{} must be finite", flag));
  if (f.distance && !(*f.distance > 0 && std::isfinite(*f.distance)))
    throw facet::InputError("--distance must be finite and > 0");
  if (f.ortho) {
    c.projection = facet::Projection::kOrthographic;
    c.ortho_height = *f.ortho;
  }
  if (f.fov) c.fov_y_degrees = *f.fov;
  // The field of view must be right before it frames anything (a distance of ∞ for fov 0).
  facet::Camera field = c;
  facet::check_camera(field, camera_flag_names(f));
  const bool automatic = c.fit_depth_range;  // a bare model's camera
  if (orbit || (automatic && !placed && (f.size || f.fov || f.ortho))) {
    facet::Orbit where;
    where.azimuth_degrees = f.azimuth.value_or(where.azimuth_degrees);
    where.elevation_degrees = f.elevation.value_or(where.elevation_degrees);
    where.distance = f.distance.value_or(0.0f);
    scene.frame(where);
    if (f.ortho) c.ortho_height = *f.ortho;
  }
  if (f.camera_pos) c.position = parse_vec3(*f.camera_pos, "--camera-pos");
  if (f.look_at) c.look_at = parse_vec3(*f.look_at, "--look-at");
  if (f.up) c.up = parse_vec3(*f.up, "--up");
  if (f.near_plane) c.near_plane = *f.near_plane;
  if (f.far_plane) c.far_plane = *f.far_plane;
  if (f.near_plane || f.far_plane) c.fit_depth_range = false;
  const std::string warning = facet::check_camera(c, camera_flag_names(f));
  if (warning.empty()) return;
  // Located at the input, like every warning (SPEC §2): its camera is what was changed.
  if (f.strict) throw facet::InputError(f.input, 0, warning);
  fmt::print(stderr, "warning: {}: {}\n", f.input, warning);
}

facet::Scene load_scene(const RenderFlags& f) {
  std::error_code ec;
  if (!f.limits.sandbox.empty() && !std::filesystem::is_directory(f.limits.sandbox, ec))
    throw facet::InputError(f.limits.sandbox, 0, "--sandbox: not a folder");
  facet::LoadOptions load;
  load.limits = f.limits;
  load.strict = f.strict;
  if (f.up_axis) load.up_axis = facet::parse_enum<facet::Axis>(*f.up_axis, "--up-axis");
  load.map_kd = f.map_kd;
  load.map_normal = f.map_normal;
  facet::Scene scene = f.input == kDemoInput && !std::filesystem::exists(f.input)
                           ? facet::Scene::demo(load)
                           : facet::Scene::load(f.input, load);
  for (const std::string& warning : scene.info().warnings)
    fmt::print(stderr, "warning: {}\n", warning);

  facet::RenderOptions& o = scene.options();
  if (f.size) {
    // A side of any number of digits is a side: one too large for an int stays too large
    // (INT_MAX), for the range check to refuse by name; anything else is not WxH.
    auto side = [](std::string_view text) -> std::optional<int> {
      const std::string_view digits = text.substr(!text.empty() && text[0] == '-');
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string_view::npos)
        return std::nullopt;
      const std::optional<int> value = parse_whole<int>(text);
      return value ? value : text[0] == '-' ? INT_MIN : INT_MAX;
    };
    const std::string_view text(*f.size);
    const size_t x = text.find('x');
    const auto w = x == std::string_view::npos ? std::nullopt : side(text.substr(0, x));
    const auto h = x == std::string_view::npos ? std::nullopt : side(text.substr(x + 1));
    if (!w || !h) throw facet::InputError("--size expects WxH, not \"" + *f.size + "\"");
    o.width = *w;
    o.height = *h;
  }
  if (f.msaa) o.msaa = *f.msaa;
  if (f.ssaa) o.ssaa = *f.ssaa;
  if (f.anisotropy) o.anisotropy = *f.anisotropy;
  if (f.shadow_map_size) o.shadow_map_size = *f.shadow_map_size;
  if (f.threads) o.threads = *f.threads;
  if (f.cache_shadows) o.cache_shadows = true;
  if (f.exposure) o.exposure = *f.exposure;
  if (f.filter) o.filter = facet::parse_enum<facet::TextureFilter>(*f.filter, "--filter");
  if (f.shadows) o.shadows = facet::parse_enum<facet::ShadowMode>(*f.shadows, "--shadows");
  if (f.cull) o.cull = facet::parse_enum<facet::CullMode>(*f.cull, "--cull");
  if (f.backend) o.backend = facet::parse_enum<facet::Backend>(*f.backend, "--backend");
  if (f.light_rig) o.light_rig = facet::parse_enum<facet::LightRig>(*f.light_rig, "--light-rig");
  if (f.background) {
    o.transparent_background = *f.background == "transparent";
    if (!o.transparent_background) o.background = parse_vec3(*f.background, "--background");
  }
  apply_camera_flags(f, scene);
  return scene;
}

// The frame's warnings (SPEC §2: a picture that is probably not what was meant), or with
// --strict the first of them as the error.
void report_frame_warnings(const facet::FrameStats& stats, bool strict) {
  for (const std::string& warning : stats.warnings) {
    if (strict) throw facet::InputError(warning);
    fmt::print(stderr, "warning: {}\n", warning);
  }
}

std::string stats_json(const facet::FrameStats& s, uint64_t peak_rss_kb) {
  return fmt::format(
      "{{\"ms\":{{\"vertex\":{:.3f},\"setup\":{:.3f},\"bin\":{:.3f},\"raster\":{:.3f},"
      "\"shade\":{:.3f},\"resolve\":{:.3f},\"shadow\":{:.3f},\"total\":{:.3f}}},"
      "\"triangles\":{{\"in\":{},\"after_cull\":{},\"after_clip\":{}}},"
      "\"shadow_faces_drawn\":{},\"threads\":{},"
      "\"peak_memory_bytes\":{}}}",
      s.vertex_ms, s.setup_ms, s.bin_ms, s.raster_ms, s.shade_ms, s.resolve_ms, s.shadow_ms,
      s.total_ms, s.triangles_in, s.triangles_after_cull, s.triangles_after_clip,
      s.shadow_faces_drawn, s.threads, peak_rss_kb * 1024);
}

uint64_t peak_rss_kb() {
  FILE* status = std::fopen("/proc/self/status", "r");
  if (!status) return 0;
  char line[256];
  uint64_t kb = 0;
  while (std::fgets(line, sizeof line, status))
    if (std::sscanf(line, "VmHWM: %" SCNu64 " kB", &kb) == 1) break;
  std::fclose(status);
  return kb;
}

// Refuses an output that is one of the scene's own inputs (the next run would render what this
// one wrote: a texture, the model) and a file named as two outputs.
void check_outputs_are_not_inputs(const std::vector<std::string>& outputs,
                                  const facet::SceneInfo& info) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (size_t i = 0; i < outputs.size(); ++i) {
    for (size_t j = 0; j < i; ++j)
      if (fs::absolute(outputs[i], ec).lexically_normal() ==
              fs::absolute(outputs[j], ec).lexically_normal() ||
          fs::equivalent(outputs[i], outputs[j], ec))
        throw facet::InputError(outputs[i], 0, "named as two outputs");
    if (!fs::exists(outputs[i], ec)) continue;
    for (const std::string& input : info.files)
      if (fs::equivalent(outputs[i], input, ec))
        throw facet::InputError(outputs[i], 0,
                                "is one of the scene's own inputs (" + input +
                                    "): the next render would read what this one wrote");
  }
}

// One file `render` writes: -o (colour), --depth (window depth), --linear, or an --aov.
struct OutputRequest {
  facet::Aov aov;
  std::string path;
};

// "NAME=FILE" of --aov (SPEC §10).
OutputRequest parse_aov_flag(const std::string& text) {
  const size_t equals = text.find('=');
  if (equals == std::string::npos || equals + 1 == text.size())
    throw facet::InputError("--aov must be NAME=FILE (NAME one of " +
                            facet::enum_name_list<facet::Aov>() + "), not \"" + text + "\"");
  return {facet::parse_enum<facet::Aov>(text.substr(0, equals), "--aov NAME"),
          text.substr(equals + 1)};
}

int run_render(const RenderFlags& f, const std::vector<OutputRequest>& requests, int png_level,
               bool stats) {
  // Check every output's type before any work, so a bad name writes nothing.
  for (const OutputRequest& request : requests) facet::check_output_path(request.path, request.aov);
  facet::Scene scene = load_scene(f);
  std::vector<std::string> outputs;
  for (const OutputRequest& request : requests) {
    outputs.push_back(request.path);
    scene.options().aovs |= facet::aov_bit(request.aov);
  }
  check_outputs_are_not_inputs(outputs, scene.info());
  facet::Renderer renderer;
  facet::Framebuffer frame;
  facet::FrameStats frame_stats = renderer.render(scene, frame);
  report_frame_warnings(frame_stats, f.strict);
  // All or nothing: every file written beside its target first, then all renamed into place.
  facet::OutputFiles files;
  for (const OutputRequest& request : requests)
    files.add_output(request.path, frame, request.aov, png_level);
  files.commit();
  if (stats) fmt::print("{}\n", stats_json(frame_stats, peak_rss_kb()));
  return 0;
}

double median(std::vector<double> values) {
  std::sort(values.begin(), values.end());
  size_t n = values.size();
  return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

int run_bench(const RenderFlags& f, int frames, int warmup, const std::vector<std::string>& aovs) {
  if (frames < 1) throw facet::InputError("--frames must be at least 1");
  if (warmup < 0) throw facet::InputError("--warmup must be 0 or more");
  uint32_t aov_bits = 0;
  for (const std::string& name : aovs)
    aov_bits |= facet::aov_bit(facet::parse_enum<facet::Aov>(name, "--aov"));
  facet::Scene scene = load_scene(f);
  scene.options().aovs |= aov_bits;
  facet::Renderer renderer;
  facet::Framebuffer frame;
  for (int i = 0; i < warmup; ++i) {
    const facet::FrameStats s = renderer.render(scene, frame);
    if (i == 0) report_frame_warnings(s, f.strict);
  }
  std::vector<double> total, vertex, setup, bin, raster, shade, resolve, shadow;
  int threads = 1;
  for (int i = 0; i < frames; ++i) {
    facet::FrameStats s = renderer.render(scene, frame);
    if (i == 0 && warmup == 0) report_frame_warnings(s, f.strict);
    total.push_back(s.total_ms);
    vertex.push_back(s.vertex_ms);
    setup.push_back(s.setup_ms);
    bin.push_back(s.bin_ms);
    raster.push_back(s.raster_ms);
    shade.push_back(s.shade_ms);
    resolve.push_back(s.resolve_ms);
    shadow.push_back(s.shadow_ms);
    threads = s.threads;
  }
  fmt::print(
      "{{\"frames\":{},\"width\":{},\"height\":{},\"triangles\":{},\"threads\":{},"
      "\"median_ms\":{:.3f},\"min_ms\":{:.3f},\"stages_median_ms\":{{\"vertex\":{:.3f},"
      "\"setup\":{:.3f},\"bin\":{:.3f},\"raster\":{:.3f},\"shade\":{:.3f},\"resolve\":{:.3f},"
      "\"shadow\":{:.3f}}}}}\n",
      frames, frame.width, frame.height, scene.info().triangles, threads, median(total),
      *std::min_element(total.begin(), total.end()), median(vertex), median(setup), median(bin),
      median(raster), median(shade), median(resolve), median(shadow));
  return 0;
}

// What `facet view` adds to the render options (SPEC §8).
struct ViewFlags {
  std::string window;  // empty: the build's default
  std::string hud = "on";
  int frames = 0;
  std::string screenshot;
  int hold_ms = 0;
};

int run_view(const RenderFlags& f, const ViewFlags& v) {
#if FACET_HAVE_VIEWER
  facet::ViewerOptions options;
  options.window = v.window;
  options.hud = v.hud == "on";
  options.frames = v.frames;
  options.screenshot = v.screenshot;
  options.hold_ms = v.hold_ms;
  options.title = "facet - " + f.input;
  // Everything about the window is checked before the scene loads, so a typo costs no time.
  if (options.window.empty()) options.window = facet::default_window_backend();
  facet::check_viewer_options(options);
  facet::Scene scene = load_scene(f);
  return facet::run_viewer(scene, options);
#else
  (void)f;
  (void)v;
  throw facet::InputError(
      "facet view: this build has no window back-end (it needs SDL2, or the Windows build)");
#endif
}

int run_info(const RenderFlags& f) {
  facet::Scene scene = load_scene(f);
  facet::SceneInfo info = scene.info();
  fmt::print("input: {}\n", f.input);
  fmt::print("triangles: {}\nvertices: {}\nobjects: {}\nmaterials: {}\n", info.triangles,
             info.vertices, info.objects, info.materials);
  fmt::print("textures: {}\n", info.textures.size());
  for (const auto& t : info.textures) fmt::print("  {} ({}x{})\n", t.path, t.width, t.height);
  fmt::print("bounds: [{:g}, {:g}, {:g}] .. [{:g}, {:g}, {:g}]\n", info.bounds_min[0],
             info.bounds_min[1], info.bounds_min[2], info.bounds_max[0], info.bounds_max[1],
             info.bounds_max[2]);
  fmt::print("warnings: {}\n", info.warnings.size());
  for (const auto& w : info.warnings) fmt::print("  {}\n", w);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"facet: a software rasterizer (see README.md and SPEC.md)"};
  app.require_subcommand(0, 1);
  bool show_version = false;
  app.add_flag("--version", show_version, "print version, build, SIMD targets and backends");

  RenderFlags render_flags, bench_flags, info_flags, view_flags;
  std::string output, depth, linear;
  std::vector<std::string> aov_flags;
  bool stats = false;
  int png_level = facet::kDefaultPngLevel;
  CLI::App* render = app.add_subcommand("render", "render INPUT to a PNG");
  add_render_flags(*render, render_flags);
  render->add_option("-o,--output", output, "output PNG")->required();
  render->add_option("--depth", depth, "also write window depth (.npy or .pfm)");
  render->add_option("--linear", linear, "also write linear RGB before exposure (.npy or .pfm)");
  render
      ->add_option("--aov", aov_flags,
                   "also write output NAME (" + facet::enum_name_list<facet::Aov>() +
                       ") to FILE: .npy; .pfm for depths, normal and linear; 16-bit .png (id+1) "
                       "for ids; repeatable")
      ->type_name("NAME=FILE")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  render->add_flag("--stats", stats, "print per-stage times and counts as JSON on stdout");
  render
      ->add_option_function<std::string>(
          "--png-level",
          [&png_level](const std::string& text) {
            const std::optional<int> value = parse_whole<int>(text);
            if (!value || *value < 0 || *value > 9)
              throw CLI::ValidationError(
                  "--png-level", fmt::format("must be a whole number in 0..9, not \"{}\"", text));
            png_level = *value;
          },
          "PNG compression: 0 (fastest, largest) to 9 (smallest, slowest)")
      ->type_name("0..9")
      ->default_str(std::to_string(png_level));

  ViewFlags view;
  CLI::App* view_app = app.add_subcommand("view", "open INPUT in an interactive window (F1: keys)");
  add_render_flags(*view_app, view_flags);
  view_app->add_option("--window", view.window, "window back-end: sdl, or gdi on Windows")
      ->check(CLI::IsMember({"sdl", "gdi"}));
  view_app->add_option("--hud", view.hud, "overlay with fps, stage times and settings: on, off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  view_app
      ->add_option("--frames", view.frames,
                   "render this many frames, present each, then exit (0 = interactive)")
      ->capture_default_str();
  view_app->add_option("--screenshot", view.screenshot,
                       "with --frames: save the last presented frame (PNG)");
  view_app
      ->add_option("--hold-ms", view.hold_ms,
                   "with --frames: keep the last frame on screen this long before exiting")
      ->capture_default_str();

  int frames = 10, warmup = 2;
  CLI::App* bench = app.add_subcommand("bench", "time N frames of INPUT; JSON on stdout");
  add_render_flags(*bench, bench_flags);
  bench->add_option("--frames", frames, "frames to time")->capture_default_str();
  bench->add_option("--warmup", warmup, "frames rendered before timing")->capture_default_str();
  std::vector<std::string> bench_aovs;
  bench->add_option("--aov", bench_aovs,
                    "also compute this output each frame, as render --aov would (repeatable; the "
                    "shade stage's time includes it)");

  CLI::App* info = app.add_subcommand("info", "describe INPUT: counts, textures, bounds, warnings");
  add_render_flags(*info, info_flags);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }

  // Pins the kernels before anything dispatches: tests that compare bytes across machines (the
  // Windows build under Wine tops out at SSE4) set it.
  if (const char* simd = std::getenv("FACET_SIMD"); simd && *simd) {
    if (!facet::cap_simd_target(simd)) {
      fmt::print(stderr,
                 "error: FACET_SIMD: '{}' is not a SIMD target this CPU and build have ({})\n",
                 simd, facet::simd_targets_compiled());
      return 2;
    }
  }

  try {
    if (show_version) {
      fmt::print(
          "facet {} ({} build)\nSIMD: {} in use; compiled in: {}\n"
          "CUDA backend: {}\n",
          facet::version(), facet::build_type(), facet::simd_target(),
          facet::simd_targets_compiled(), facet::cuda_status());
      return 0;
    }
    if (render->parsed()) {
      std::vector<OutputRequest> requests = {{facet::Aov::kColor, output}};
      if (!depth.empty()) requests.push_back({facet::Aov::kWindowDepth, depth});
      if (!linear.empty()) requests.push_back({facet::Aov::kLinear, linear});
      for (const std::string& flag : aov_flags) requests.push_back(parse_aov_flag(flag));
      return run_render(render_flags, requests, png_level, stats);
    }
    if (bench->parsed()) return run_bench(bench_flags, frames, warmup, bench_aovs);
    if (view_app->parsed()) return run_view(view_flags, view);
    if (info->parsed()) return run_info(info_flags);
    fmt::print(stderr, "{}", app.help());
    return 2;
  } catch (const facet::InputError& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    // What the limits did not foresee: named at the input, with what to do about it.
    const RenderFlags& flags = render->parsed()     ? render_flags
                               : bench->parsed()    ? bench_flags
                               : view_app->parsed() ? view_flags
                                                    : info_flags;
    fmt::print(stderr,
               "error: {}: out of memory (lower the --max-* limits, or give the process more "
               "memory)\n",
               flags.input);
    return 1;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
