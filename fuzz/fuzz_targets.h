// facet's fuzz entry points (issue 7): plain functions, one per target, compiled both into the
// libFuzzer executables (libfuzzer_main.cpp, built with FACET_FUZZ=ON and clang) and into the
// normal build's regression test (tests/fuzz/), which replays fuzz/corpus/ and fuzz/regressions/
// through them. Each takes arbitrary bytes and must return normally: bad input is an
// InputError, which the entry point swallows; anything else (a crash, a sanitizer report, any
// other exception) is a bug in facet.
#pragma once

#include <cstddef>
#include <cstdint>

#include "facet/facet.h"

namespace facet::fuzz {

int obj(const uint8_t* data, size_t size);       // OBJ text, with a fixed a.mtl beside it
int ply(const uint8_t* data, size_t size);       // PLY (ASCII or binary), parse_ply + build_mesh
int stl(const uint8_t* data, size_t size);       // STL (ASCII or binary), parse_stl + build_mesh
int mtl(const uint8_t* data, size_t size);       // MTL text parsed, map paths sandbox-checked
int tga(const uint8_t* data, size_t size);       // decode_tga
int png(const uint8_t* data, size_t size);       // decode_png (libspng)
int stb(const uint8_t* data, size_t size);       // decode_stb: JPEG and BMP
int scene(const uint8_t* data, size_t size);     // scene JSON: parse_json + load_scene_text
int sandbox(const uint8_t* data, size_t size);   // a path read under --sandbox: never escapes
int pipeline(const uint8_t* data, size_t size);  // a SceneData built from the bytes, rendered

struct Target {
  const char* name;  // the folder name under fuzz/corpus/ and fuzz/regressions/
  int (*run)(const uint8_t* data, size_t size);
};
inline constexpr Target kTargets[] = {
    {"obj", obj}, {"ply", ply}, {"stl", stl},     {"mtl", mtl},         {"tga", tga},
    {"png", png}, {"stb", stb}, {"scene", scene}, {"sandbox", sandbox}, {"pipeline", pipeline}};

// Limits small enough that no input can make a target allocate more than a few tens of MiB or run
// for more than a few milliseconds, and a sandbox (the fixture folder) that keeps every read
// inside the fixture: what the fuzzer tests is that the limits are enforced, not the machine.
Limits fuzz_limits();

// A private folder (made once per process, removed at exit) holding a.obj, a.mtl, t.tga and
// t.png, for the inputs that name files: OBJ mtllib, MTL maps, scene meshes and textures.
const char* fixture_dir();
// The fixture's box/ (the sandbox target's folder) and the text of the only file outside it
// that box/'s links lead to.
std::string sandbox_box_dir();
extern const char* const kOutside;

}  // namespace facet::fuzz
