// A window that shows finished frames and reports input: the only platform-dependent part of
// the viewer. A back-end (SDL2 in sdl_presenter.cpp, Win32 GDI in gdi_presenter.cpp) turns its
// events into an InputState and copies a Framebuffer's rgba8 rows to the screen; everything
// else (camera, HUD, render thread) lives in viewer.cpp and never sees a platform header.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "facet/facet.h"

namespace facet {

// The keys the viewer binds (viewer.cpp has the table). Back-ends map their own codes to these
// and drop every other key.
// clang-format off
enum class Key {
  kW, kA, kS, kD, kQ, kE,
  kLeft, kRight, kUp, kDown,
  kShift,
  kEscape, kF1, kF12, kP,
  kL, kM, kT, kX, kH, kR,
  kCount
};
// clang-format on
constexpr int kKeyCount = int(Key::kCount);

// What happened since the previous poll. `held` is the state now; the rest accumulate and are
// cleared by the viewer once consumed.
struct InputState {
  std::array<bool, kKeyCount> held{};
  std::vector<Key> pressed;        // key-down events in order, auto-repeat left out
  float drag_dx = 0, drag_dy = 0;  // pixels the mouse moved with the left button down
  float wheel = 0;                 // notches, positive away from the user
  int width = 0, height = 0;       // client area in pixels, kept current
  bool exposed = false;            // the window lost its contents and needs the frame again
  bool quit = false;               // the user closed the window

  bool is_held(Key key) const { return held[size_t(key)]; }
  void clear_events() {
    pressed.clear();
    drag_dx = drag_dy = wheel = 0;
    exposed = false;
  }
};

class Presenter {
 public:
  virtual ~Presenter() = default;
  // Handles every pending window event without blocking; false once the window is gone.
  virtual bool poll(InputState& input) = 0;
  // Shows `frame` (rows top first, RGBA bytes), scaled to the client area if their sizes
  // differ. The frame's memory is read during the call only.
  virtual void present(const Framebuffer& frame) = 0;
};

// Back-ends, each defined only where CMake compiles it in (FACET_HAVE_SDL2, FACET_HAVE_GDI);
// each opens a window with a client area of width×height and throws std::runtime_error when it
// cannot. make_sdl_presenter opens the SDL module beside the executable first (sdl_module.cpp).
std::unique_ptr<Presenter> make_sdl_presenter(const std::string& title, int width, int height);
// The SDL module's entry point, `facet_sdl_open`: a new presenter, or nullptr with the reason in
// `error` (or *no_display set where SDL found only a driver that shows nothing).
using SdlOpen = Presenter* (*)(const char* title, int width, int height, char* error,
                               size_t error_size, int* no_display);
// Throws InputError "no display: …" where SDL could open no window: on a desktop system no X11
// or Wayland display is named and SDL_VIDEODRIVER chooses no driver. (SDL would otherwise fall
// back to a driver that shows nothing, and the viewer would run unseen until killed.)
void check_sdl_display();
std::unique_ptr<Presenter> make_gdi_presenter(const std::string& title, int width, int height);

}  // namespace facet
