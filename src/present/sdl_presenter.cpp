// The SDL2 back-end: a resizable window, SDL's software renderer and one streaming texture in
// SDL_PIXELFORMAT_RGBA32 (SDL_PIXELFORMAT_ABGR8888 on a little-endian machine), whose bytes are
// facet's R,G,B,A order, so a frame goes to the texture with one row copy and no conversion.
// It is built as its own module (libfacet_sdl.so, opened by sdl_module.cpp when a window is
// asked for), so that SDL2 and the ~45 window-system and audio libraries it needs are loaded by
// `facet view` alone (SPEC §10); it uses nothing of facet's but the header-only Presenter.
#include <SDL.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>
#include <utility>

#include "present/presenter.h"

namespace facet {
namespace {

// SDL scancodes name physical keys, so W/A/S/D stay where they are on any keyboard layout.
constexpr std::pair<SDL_Scancode, Key> kKeyMap[] = {
    {SDL_SCANCODE_W, Key::kW},           {SDL_SCANCODE_A, Key::kA},
    {SDL_SCANCODE_S, Key::kS},           {SDL_SCANCODE_D, Key::kD},
    {SDL_SCANCODE_Q, Key::kQ},           {SDL_SCANCODE_E, Key::kE},
    {SDL_SCANCODE_LEFT, Key::kLeft},     {SDL_SCANCODE_RIGHT, Key::kRight},
    {SDL_SCANCODE_UP, Key::kUp},         {SDL_SCANCODE_DOWN, Key::kDown},
    {SDL_SCANCODE_LSHIFT, Key::kShift},  {SDL_SCANCODE_RSHIFT, Key::kShift},
    {SDL_SCANCODE_ESCAPE, Key::kEscape}, {SDL_SCANCODE_F1, Key::kF1},
    {SDL_SCANCODE_F12, Key::kF12},       {SDL_SCANCODE_P, Key::kP},
    {SDL_SCANCODE_L, Key::kL},           {SDL_SCANCODE_M, Key::kM},
    {SDL_SCANCODE_T, Key::kT},           {SDL_SCANCODE_X, Key::kX},
    {SDL_SCANCODE_H, Key::kH},           {SDL_SCANCODE_R, Key::kR},
};

bool map_scancode(SDL_Scancode code, Key& key) {
  for (const auto& [from, to] : kKeyMap) {
    if (from == code) {
      key = to;
      return true;
    }
  }
  return false;
}

// Drivers that open no window anyone sees; SDL reaches them when the real ones fail.
bool shows_nothing(const char* driver) {
  const std::string name = driver ? driver : "";
  return name == "offscreen" || name == "dummy" || name == "evdev";
}

// SDL opened only a driver that shows nothing: facet_sdl_open reports it as no display.
struct NoDisplay : std::runtime_error {
  NoDisplay() : std::runtime_error("no display") {}
};

class SdlPresenter final : public Presenter {
 public:
  SdlPresenter(const std::string& title, int width, int height) {
    // The GL renderer would run on llvmpipe here and take a core from facet (PITFALLS.md).
    SDL_SetHint(SDL_HINT_RENDER_DRIVER, "software");
    // A compositor-less X server (Xvfb) is all the tests have; never block on vsync there.
    SDL_SetHint(SDL_HINT_RENDER_VSYNC, "0");
    if (SDL_Init(SDL_INIT_VIDEO) != 0) fail("SDL_Init");
    if (shows_nothing(SDL_GetCurrentVideoDriver()) && !std::getenv("SDL_VIDEODRIVER")) {
      SDL_Quit();
      throw NoDisplay();
    }
    window_ = SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, width,
                               height, SDL_WINDOW_RESIZABLE);
    if (!window_) fail("SDL_CreateWindow");
    renderer_ = SDL_CreateRenderer(window_, -1, SDL_RENDERER_SOFTWARE);
    if (!renderer_) fail("SDL_CreateRenderer");
  }

  ~SdlPresenter() override {
    if (texture_) SDL_DestroyTexture(texture_);
    if (renderer_) SDL_DestroyRenderer(renderer_);
    if (window_) SDL_DestroyWindow(window_);
    SDL_Quit();
  }

  bool poll(InputState& input) override {
    SDL_Event event;
    while (SDL_PollEvent(&event)) {
      Key key;
      switch (event.type) {
        case SDL_QUIT:
          input.quit = true;
          break;
        case SDL_KEYDOWN:
          if (!map_scancode(event.key.keysym.scancode, key)) break;
          input.held[size_t(key)] = true;
          if (!event.key.repeat) input.pressed.push_back(key);
          break;
        case SDL_KEYUP:
          if (map_scancode(event.key.keysym.scancode, key)) input.held[size_t(key)] = false;
          break;
        case SDL_MOUSEMOTION:
          if (event.motion.state & SDL_BUTTON_LMASK) {
            input.drag_dx += float(event.motion.xrel);
            input.drag_dy += float(event.motion.yrel);
          }
          break;
        case SDL_MOUSEWHEEL:
          input.wheel += float(event.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -event.wheel.y
                                                                               : event.wheel.y);
          break;
        case SDL_WINDOWEVENT:
          if (event.window.event == SDL_WINDOWEVENT_EXPOSED) input.exposed = true;
          // Keys held while the window loses focus never send their key-up.
          if (event.window.event == SDL_WINDOWEVENT_FOCUS_LOST) input.held.fill(false);
          break;
        default:
          break;
      }
    }
    SDL_GetWindowSize(window_, &input.width, &input.height);
    return !input.quit;
  }

  void present(const Framebuffer& frame) override {
    if (frame.width <= 0 || frame.height <= 0) return;
    if (!texture_ || frame.width != texture_width_ || frame.height != texture_height_) {
      if (texture_) SDL_DestroyTexture(texture_);
      texture_ = SDL_CreateTexture(renderer_, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING,
                                   frame.width, frame.height);
      if (!texture_) fail("SDL_CreateTexture");
      texture_width_ = frame.width;
      texture_height_ = frame.height;
    }
    SDL_UpdateTexture(texture_, nullptr, frame.rgba8.data(), frame.width * 4);
    SDL_RenderClear(renderer_);
    SDL_RenderCopy(renderer_, texture_, nullptr, nullptr);
    SDL_RenderPresent(renderer_);
  }

 private:
  [[noreturn]] static void fail(const char* what) {
    throw std::runtime_error(std::string("SDL: ") + what + " failed: " + SDL_GetError());
  }

  SDL_Window* window_ = nullptr;
  SDL_Renderer* renderer_ = nullptr;
  SDL_Texture* texture_ = nullptr;
  int texture_width_ = 0, texture_height_ = 0;
};

}  // namespace

}  // namespace facet

// The module's one entry point (SdlOpen in presenter.h): no exception crosses the module's edge.
extern "C" __attribute__((visibility("default"))) facet::Presenter* facet_sdl_open(
    const char* title, int width, int height, char* error, size_t error_size, int* no_display) {
  try {
    return new facet::SdlPresenter(title, width, height);
  } catch (const facet::NoDisplay&) {
    *no_display = 1;
  } catch (const std::exception& e) {
    std::snprintf(error, error_size, "%s", e.what());
  }
  return nullptr;
}
