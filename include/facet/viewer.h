// `facet view` (SPEC §8): a window on a scene, with the camera under the keyboard and mouse.
// The UI thread owns the window and the camera; a render thread renders snapshots of them into
// one of two Framebuffers and hands each finished frame over, so input never waits for a frame.
#pragma once

#include <string>

#include "facet/facet.h"

namespace facet {

struct ViewerOptions {
  std::string window;      // "sdl" or "gdi"; empty: default_window_backend()
  bool hud = true;         // fps, stage times, triangles, settings
  int frames = 0;          // > 0: render this many frames, present each, then exit
  std::string screenshot;  // with frames: the last presented frame is saved here (PNG)
  int hold_ms = 0;         // with frames: keep the last frame on screen this long before exiting
  std::string title = "facet";
};

// "sdl" where SDL2 is compiled in, else "gdi" (the Windows build); empty when neither is.
const char* default_window_backend();

// Throws InputError for options out of range or a window back-end not in this build.
void check_viewer_options(const ViewerOptions& options);

// Runs until Esc or the window is closed (or, with frames, until the last frame is presented
// and saved), then returns the exit code (0). Prints a one-line fps summary on stderr. Throws
// InputError for what check_viewer_options refuses and for render options out of range (both
// before any window opens), std::runtime_error when the window cannot be opened or a frame
// fails.
int run_viewer(Scene& scene, const ViewerOptions& options);

}  // namespace facet
