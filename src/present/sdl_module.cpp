// Opens the SDL back-end (sdl_presenter.cpp, built as the module FACET_SDL_MODULE beside the
// facet executable) when `facet view` asks for a window, and only then: the executable itself
// links no SDL, so `render`, `info` and `bench` load no window-system or audio library
// (SPEC §10; test CliTest.RenderLoadsNoWindowSystemLibrary).
#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "present/presenter.h"

namespace facet {
namespace {

constexpr const char* kNoDisplay = "no display: set DISPLAY (or use facet render)";

// The module's entry point, from the module beside the running executable, opened once and
// never closed (presenters it made may live to the end of the process).
SdlOpen sdl_entry() {
  static const SdlOpen entry = [] {
    std::error_code ec;
    const std::filesystem::path executable = std::filesystem::read_symlink("/proc/self/exe", ec);
    const std::string module = (executable.parent_path() / FACET_SDL_MODULE).string();
    void* handle = dlopen(module.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!handle)
      throw std::runtime_error(std::string("cannot load the SDL window module: ") + dlerror());
    auto open = reinterpret_cast<SdlOpen>(dlsym(handle, "facet_sdl_open"));
    if (!open) throw std::runtime_error(module + ": no facet_sdl_open in it");
    return open;
  }();
  return entry;
}

}  // namespace

void check_sdl_display() {
  const auto named = [](const char* variable) {
    const char* value = std::getenv(variable);
    return value && *value;
  };
  if (!named("DISPLAY") && !named("WAYLAND_DISPLAY") && !named("SDL_VIDEODRIVER"))
    throw InputError(kNoDisplay);
}

std::unique_ptr<Presenter> make_sdl_presenter(const std::string& title, int width, int height) {
  check_sdl_display();  // the likelier reason when SDL cannot start, said plainly
  char error[512] = "";
  int no_display = 0;
  Presenter* presenter =
      sdl_entry()(title.c_str(), width, height, error, sizeof error, &no_display);
  if (no_display) throw InputError(kNoDisplay);
  if (!presenter) throw std::runtime_error(error);
  return std::unique_ptr<Presenter>(presenter);
}

}  // namespace facet
