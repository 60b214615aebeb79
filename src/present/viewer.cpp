// The viewer: key bindings, the UI loop and the render thread. Two Framebuffers take turns: the
// render thread draws into `work`, then, under the mutex, swaps it with `latest`, which only the
// UI thread reads (to present or save it) and only under the same mutex. The UI thread never
// waits for a frame (it wakes every few ms for input), the render thread at most for one present
// before its swap, and after the first frame at a size no framebuffer is allocated again.
#include "facet/viewer.h"

#include <fmt/core.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "facet/image_file.h"
#include "present/camera_controller.h"
#include "present/presenter.h"
#include "present/text_overlay.h"

namespace facet {
namespace {

using Clock = std::chrono::steady_clock;

// The UI loop wakes at least this often to read input, even while no frame arrives.
constexpr auto kInputPeriod = std::chrono::milliseconds(8);
// A longer gap between two input steps (a stalled window, a debugger) is not turned into one
// huge jump of the camera.
constexpr double kMaxStepSeconds = 0.1;
// Weight of the newest frame in the HUD's running fps average.
constexpr double kFpsSmoothing = 0.2;
constexpr double kNoticeSeconds = 3;

// The F1 overlay; a tab separates the key column from its meaning. README.md has the same table.
const std::vector<std::string> kHelp = {
    "W / S\tforward / back",
    "A / D\tleft / right",
    "Q / E\tup / down",
    "arrows\tturn (yaw, pitch)",
    "left drag\torbit about the look-at point",
    "wheel\tdolly towards / away",
    "Shift\tfaster (x4)",
    "L\tshadows off / map / ray",
    "M\tMSAA 1 / 4",
    "T\ttexture filter",
    "X\twireframe",
    "H\tHUD",
    "R\treset the camera",
    "P, F12\tscreenshot (facet-N.png)",
    "F1\tthis help",
    "Esc\tquit",
};

// What the UI asks the render thread to draw.
struct FrameRequest {
  Camera camera;
  RenderOptions options;
  bool wireframe = false;
  bool hud = true;
  bool help = false;
  bool ray_notice = false;  // say that ray shadows are not in this build
};

class Viewer {
 public:
  Viewer(Scene& scene, const ViewerOptions& options)
      : scene_(scene), options_(options), initial_camera_(scene.camera()) {
    const SceneInfo info = scene.info();
    const float dx = info.bounds_max[0] - info.bounds_min[0],
                dy = info.bounds_max[1] - info.bounds_min[1],
                dz = info.bounds_max[2] - info.bounds_min[2];
    controller_ = std::make_unique<CameraController>(std::sqrt(dx * dx + dy * dy + dz * dz));
    triangles_ = info.triangles;
    request_.camera = scene.camera();
    request_.options = scene.options();
    // Lights and geometry never move in the viewer, only the camera: draw shadow maps once.
    request_.options.cache_shadows = true;
    request_.hud = options.hud;
  }

  int run(Presenter& presenter);

 private:
  void render_loop();
  void decorate(Framebuffer& frame, const FrameRequest& request, const FrameStats& stats,
                double fps);
  // Applies a toggle key to `wanted`; true when that changes the frame.
  bool handle_key(Key key, FrameRequest& wanted, bool& quit);
  void save_screenshot(const std::string& path, const Framebuffer& frame);
  std::string next_screenshot_name() const;

  Scene& scene_;  // touched by the render thread only, once it runs
  const ViewerOptions& options_;
  const Camera initial_camera_;
  std::unique_ptr<CameraController> controller_;
  uint64_t triangles_ = 0;

  // Shared between the threads, under mutex_.
  std::mutex mutex_;
  std::condition_variable request_changed_;
  std::condition_variable frame_ready_;
  FrameRequest request_;
  uint64_t request_version_ = 1;
  bool stop_ = false;
  Framebuffer latest_;
  bool latest_fresh_ = false;
  int frames_rendered_ = 0;
  bool ray_unavailable_ = false;
  std::exception_ptr error_;
  std::vector<double> render_ms_;  // per frame, for the exit summary

  // Render thread only.
  Framebuffer work_;
  Renderer renderer_;
  TextOverlay text_;
  std::set<std::string> warned_;  // the frame warnings printed so far
};

void Viewer::render_loop() {
  uint64_t rendered_version = 0;
  Clock::time_point last_done{};
  double fps = 0;
  for (;;) {
    FrameRequest request;
    bool back_to_back;
    {
      std::unique_lock lock(mutex_);
      // Interactive: draw only what changed. With --frames: draw exactly that many, back to back.
      const auto has_work = [&] {
        if (stop_) return true;
        if (options_.frames > 0) return frames_rendered_ < options_.frames;
        return request_version_ != rendered_version;
      };
      back_to_back = has_work();
      request_changed_.wait(lock, has_work);
      if (stop_) return;
      request = request_;
      rendered_version = request_version_;
      if (ray_unavailable_ && request.options.shadows == ShadowMode::kRay)
        request.options.shadows = ShadowMode::kOff;
    }

    scene_.camera() = request.camera;
    scene_.options() = request.options;
    FrameStats stats;
    try {
      try {
        stats = renderer_.render(scene_, work_);
      } catch (const InputError&) {
        // Ray shadows may not be in this build (no Embree): fall back to none and say so.
        if (request.options.shadows != ShadowMode::kRay) throw;
        {
          std::lock_guard lock(mutex_);
          ray_unavailable_ = true;
        }
        request.options.shadows = ShadowMode::kOff;
        request.ray_notice = true;
        scene_.options() = request.options;
        stats = renderer_.render(scene_, work_);
      }
    } catch (...) {
      std::lock_guard lock(mutex_);
      error_ = std::current_exception();
      frame_ready_.notify_all();
      return;
    }

    // A frame's warnings (nothing visible, no light) go to stderr, each text once: flying about
    // would otherwise repeat them every frame.
    for (const std::string& warning : stats.warnings)
      if (warned_.insert(warning).second) fmt::print(stderr, "warning: {}\n", warning);

    const Clock::time_point done = Clock::now();
    // Only frames drawn one right after another say how fast the viewer can go; the first
    // frame after an idle wait would count the wait.
    if (back_to_back && last_done != Clock::time_point{}) {
      const double instant = 1.0 / std::chrono::duration<double>(done - last_done).count();
      fps = fps == 0 ? instant : fps + kFpsSmoothing * (instant - fps);
    }
    last_done = done;
    if (request.wireframe) draw_wireframe(scene_, work_);
    decorate(work_, request, stats, fps);

    {
      std::lock_guard lock(mutex_);
      std::swap(work_, latest_);
      latest_fresh_ = true;
      ++frames_rendered_;
      render_ms_.push_back(stats.total_ms);
    }
    frame_ready_.notify_all();
  }
}

void Viewer::decorate(Framebuffer& frame, const FrameRequest& request, const FrameStats& stats,
                      double fps) {
  const int scale = frame.height >= 700 ? 2 : 1;
  if (request.hud) {
    const RenderOptions& o = request.options;
    std::vector<std::string> lines = {
        fmt::format("{:.1f} fps   frame {:.1f} ms   {} threads", fps, stats.total_ms,
                    stats.threads),
        fmt::format("vertex {:.1f}  setup {:.1f}  bin {:.1f}  raster {:.1f}  shade {:.1f}  "
                    "resolve {:.1f}  shadow {:.1f} ms",
                    stats.vertex_ms, stats.setup_ms, stats.bin_ms, stats.raster_ms, stats.shade_ms,
                    stats.resolve_ms, stats.shadow_ms),
        fmt::format("triangles {} in, {} after culling, {} drawn", stats.triangles_in,
                    stats.triangles_after_cull, stats.triangles_after_clip),
        fmt::format("{}x{}  msaa {}  filter {}  shadows {}  wireframe {}", o.width, o.height,
                    o.msaa, enum_name(o.filter), enum_name(o.shadows),
                    request.wireframe ? "on" : "off"),
        "F1: keys"};
    if (request.ray_notice) lines.push_back("ray shadows: not in this build (no Embree)");
    text_.draw(frame, 0, 0, lines, scale);
  }
  if (request.help) {
    int width, height;
    text_.measure(kHelp, scale, width, height);
    text_.draw(frame, std::max(0, (frame.width - width) / 2),
               std::max(0, (frame.height - height) / 2), kHelp, scale);
  }
}

bool Viewer::handle_key(Key key, FrameRequest& wanted, bool& quit) {
  RenderOptions& o = wanted.options;
  switch (key) {
    case Key::kEscape:
      quit = true;
      return false;
    case Key::kL: {
      std::lock_guard lock(mutex_);
      o.shadows = o.shadows == ShadowMode::kOff                        ? ShadowMode::kMap
                  : o.shadows == ShadowMode::kMap && !ray_unavailable_ ? ShadowMode::kRay
                                                                       : ShadowMode::kOff;
      return true;
    }
    case Key::kM:
      o.msaa = o.msaa == 1 ? 4 : 1;
      return true;
    case Key::kT:
      o.filter = TextureFilter((int(o.filter) + 1) % 4);
      return true;
    case Key::kX:
      wanted.wireframe = !wanted.wireframe;
      return true;
    case Key::kH:
      wanted.hud = !wanted.hud;
      return true;
    case Key::kF1:
      wanted.help = !wanted.help;
      return true;
    case Key::kR:
      wanted.camera = initial_camera_;
      return true;
    default:
      return false;
  }
}

std::string Viewer::next_screenshot_name() const {
  for (int i = 1;; ++i) {
    std::string name = fmt::format("facet-{}.png", i);
    std::error_code ec;
    if (!std::filesystem::exists(name, ec)) return name;
  }
}

void Viewer::save_screenshot(const std::string& path, const Framebuffer& frame) {
  write_png_rgba(path, frame.width, frame.height, frame.rgba8.data());
  fmt::print(stderr, "saved {}\n", path);
}

int Viewer::run(Presenter& presenter) {
  std::thread render_thread(&Viewer::render_loop, this);
  // Stops and joins the render thread on every way out, exceptions included.
  struct Joiner {
    Viewer& viewer;
    std::thread& thread;
    ~Joiner() {
      {
        std::lock_guard lock(viewer.mutex_);
        viewer.stop_ = true;
      }
      viewer.request_changed_.notify_all();
      thread.join();
    }
  } joiner{*this, render_thread};

  InputState input;
  FrameRequest wanted = request_;
  Framebuffer shot;  // a copy of the presented frame to save outside the lock
  std::string shot_path;
  int presented = 0, first_presented_index = 0;  // frames_rendered_ when shown
  Clock::time_point first_presented{}, last_presented{};
  Clock::time_point last_step = Clock::now();
  Clock::time_point notice_until{};
  bool quit = false, done = false;

  while (!quit && !done) {
    if (!presenter.poll(input)) break;
    const Clock::time_point now = Clock::now();
    const double step =
        std::min(std::chrono::duration<double>(now - last_step).count(), kMaxStepSeconds);
    last_step = now;

    bool changed = false;
    bool screenshot = false;
    for (Key key : input.pressed) {
      if (key == Key::kP || key == Key::kF12) {
        screenshot = true;
        continue;
      }
      changed |= handle_key(key, wanted, quit);
    }
    changed |= controller_->update(input, step, wanted.camera);
    if (input.width > 0 && input.height > 0 &&
        (input.width != wanted.options.width || input.height != wanted.options.height)) {
      wanted.options.width = input.width;  // the render size follows the window
      wanted.options.height = input.height;
      changed = true;
    }
    const bool exposed = input.exposed;
    input.clear_events();

    {
      std::unique_lock lock(mutex_);
      if (ray_unavailable_ && wanted.options.shadows == ShadowMode::kRay) {
        wanted.options.shadows = ShadowMode::kOff;
        notice_until = now + std::chrono::duration_cast<Clock::duration>(
                                 std::chrono::duration<double>(kNoticeSeconds));
        changed = true;
      }
      const bool notice = now < notice_until;
      if (notice != wanted.ray_notice) {
        wanted.ray_notice = notice;
        changed = true;
      }
      if (changed) {
        request_ = wanted;
        ++request_version_;
        request_changed_.notify_all();
      }
      frame_ready_.wait_for(lock, kInputPeriod, [&] { return latest_fresh_ || error_; });
      if (error_) std::rethrow_exception(error_);
      if (latest_fresh_ || (exposed && latest_.width > 0)) {
        presenter.present(latest_);
        if (latest_fresh_) {
          latest_fresh_ = false;
          presented = frames_rendered_;
          last_presented = Clock::now();
          if (first_presented == Clock::time_point{}) {
            first_presented = last_presented;
            first_presented_index = presented;
          }
        }
        if (options_.frames > 0 && presented >= options_.frames) {
          done = true;
          if (!options_.screenshot.empty()) shot_path = options_.screenshot;
        }
        if (screenshot) shot_path = next_screenshot_name();
        if (!shot_path.empty()) {
          shot.width = latest_.width;
          shot.height = latest_.height;
          shot.rgba8 = latest_.rgba8;  // exactly the bytes just shown, HUD included
        }
      }
    }
    if (!shot_path.empty()) {
      save_screenshot(shot_path, shot);
      shot_path.clear();
    }
  }

  // Keeps the last frame up (and repainted) for a window capture from outside; Esc cuts it short.
  if (done && options_.hold_ms > 0) {
    const Clock::time_point until = Clock::now() + std::chrono::milliseconds(options_.hold_ms);
    while (Clock::now() < until && presenter.poll(input)) {
      if (std::find(input.pressed.begin(), input.pressed.end(), Key::kEscape) !=
          input.pressed.end())
        break;
      if (input.exposed) {
        std::lock_guard lock(mutex_);
        presenter.present(latest_);
      }
      input.clear_events();
      std::this_thread::sleep_for(kInputPeriod);
    }
  }

  std::vector<double> times;
  {
    std::lock_guard lock(mutex_);
    times = render_ms_;
  }
  const double seconds = std::chrono::duration<double>(last_presented - first_presented).count();
  double median = 0;
  if (!times.empty()) {
    std::nth_element(times.begin(), times.begin() + times.size() / 2, times.end());
    median = times[times.size() / 2];
  }
  // Frames per second from the first frame shown to the last, as the window saw them.
  const int shown_span = presented - first_presented_index;
  fmt::print(stderr, "view: {} frames, {:.1f} fps ({}x{}), render median {:.1f} ms\n", times.size(),
             shown_span > 0 && seconds > 0 ? shown_span / seconds : 0.0, wanted.options.width,
             wanted.options.height, median);
  return 0;
}

}  // namespace

const char* default_window_backend() {
#if FACET_HAVE_SDL2
  return "sdl";
#elif FACET_HAVE_GDI
  return "gdi";
#else
  return "";
#endif
}

void check_viewer_options(const ViewerOptions& options) {
  const std::string backend = options.window.empty() ? default_window_backend() : options.window;
  if (backend != "sdl" && backend != "gdi")
    throw InputError("--window must be sdl or gdi, not \"" + backend + "\"");
  if (backend == "sdl" && !FACET_HAVE_SDL2)
    throw InputError("--window sdl: SDL2 is not compiled into this build");
#if FACET_HAVE_SDL2
  if (backend == "sdl") check_sdl_display();
#endif
  if (backend == "gdi" && !FACET_HAVE_GDI)
    throw InputError("--window gdi: the GDI window exists only in the Windows build");
  if (options.frames < 0) throw InputError("--frames must be 0 (interactive) or more");
  if (!options.screenshot.empty()) {
    if (options.frames == 0) throw InputError("--screenshot needs --frames N");
    check_output_path(options.screenshot, {".png"});
  }
  if (options.hold_ms < 0) throw InputError("--hold-ms must be 0 or more");
}

int run_viewer(Scene& scene, const ViewerOptions& options) {
  check_viewer_options(options);
  const std::string backend = options.window.empty() ? default_window_backend() : options.window;
  // Refuse bad options before a window opens; frame-time errors still come from the thread.
  scene.check();
  const RenderOptions& o = scene.options();

  std::unique_ptr<Presenter> presenter;
#if FACET_HAVE_SDL2
  if (backend == "sdl") presenter = make_sdl_presenter(options.title, o.width, o.height);
#endif
#if FACET_HAVE_GDI
  if (backend == "gdi") presenter = make_gdi_presenter(options.title, o.width, o.height);
#endif
  Viewer viewer(scene, options);
  return viewer.run(*presenter);
}

}  // namespace facet
