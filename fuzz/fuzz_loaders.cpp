// Fuzz targets for the loaders: OBJ and MTL text, PLY and STL (text or binary), the TGA, PNG and
// JPEG/BMP decoders, and the scene JSON. The text ones parse from memory (no file per input) with
// the fixture folder as the file's home, so mtllib, map_* and mesh paths resolve to the fixture's
// small files.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "core/diagnostics.h"
#include "fuzz_targets.h"
#include "io/image_io.h"
#include "io/obj_loader.h"
#include "io/ply_loader.h"
#include "io/stl_loader.h"
#include "scene/mesh_builder.h"
#include "scene/scene_loader.h"

namespace facet::fuzz {
namespace {

std::string in_fixture(const char* name) {
  return std::string(fixture_dir()) + "/" + name;
}

// Both settings of --strict are worth reaching; the input length picks one, so that every byte
// of the input stays text.
bool strict_for(size_t size) {
  return size % 2 == 1;
}

template <typename Body>
int guarded(Body body) {
  try {
    body();
  } catch (const InputError&) {
    // Bad input, reported as SPEC §2 wants: the expected outcome for most inputs.
  }
  return 0;
}

// A mesh loader from memory, then the mesh built in the normals mode the size picks (each reads
// the corners differently; PLY's normal and UV indices are its vertex indices).
template <typename Parse>
int mesh_target(const uint8_t* data, size_t size, const char* name, Parse parse) {
  return guarded([&] {
    const Limits limits = fuzz_limits();
    Diagnostics diagnostics(strict_for(size));
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    const MeshFile model = parse(bytes, in_fixture(name), limits, diagnostics);
    build_mesh(model, NormalsMode(size / 2 % 3));
  });
}

}  // namespace

int obj(const uint8_t* data, size_t size) {
  return guarded([&] {
    const Limits limits = fuzz_limits();
    Diagnostics diagnostics(strict_for(size));
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const MeshFile model = parse_obj(text, in_fixture("fuzz.obj"), limits, diagnostics);
    // Every normals mode reads the indices differently.
    const NormalsMode mode = NormalsMode(size / 2 % 3);
    build_mesh(model, mode);
  });
}

int ply(const uint8_t* data, size_t size) {
  return mesh_target(data, size, "fuzz.ply", parse_ply);
}

int stl(const uint8_t* data, size_t size) {
  return mesh_target(data, size, "fuzz.stl", parse_stl);
}

int mtl(const uint8_t* data, size_t size) {
  return guarded([&] {
    const Limits limits = fuzz_limits();
    Diagnostics diagnostics(strict_for(size));
    std::vector<ObjMaterial> materials;
    MaterialNames names;
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    parse_mtl(text, in_fixture("fuzz.mtl"), diagnostics, materials, names);
    // The texture paths as the scene builder would open them (decoding them is the image
    // targets' and the scene target's job): resolved and checked against the sandbox.
    for (const ObjMaterial& m : materials)
      for (const std::string* map : {&m.map_kd, &m.map_ks, &m.map_ke, &m.map_d, &m.map_bump})
        if (!map->empty()) check_sandbox(*map, limits);
  });
}

int tga(const uint8_t* data, size_t size) {
  return guarded([&] { decode_tga(data, size, "fuzz.tga", fuzz_limits()); });
}

int png(const uint8_t* data, size_t size) {
  return guarded([&] { decode_png(data, size, "fuzz.png", fuzz_limits()); });
}

int stb(const uint8_t* data, size_t size) {
  // stb decodes every pixel of whatever size the header claims (the scan data it lacks reads as
  // zeros), so a small size limit is what keeps this target fast: the header checks are the
  // same, and a 128² image has every structure a big one has.
  Limits limits = fuzz_limits();
  limits.max_texture_dimension = 128;
  return guarded([&] { decode_stb(data, size, "fuzz.jpg", limits); });
}

int scene(const uint8_t* data, size_t size) {
  return guarded([&] {
    LoadOptions options;
    options.limits = fuzz_limits();
    options.strict = strict_for(size);
    const std::string text(reinterpret_cast<const char*>(data), size);
    load_scene_text(text, in_fixture("fuzz.json"), options);
  });
}

// The input is a path, read with the fixture's box/ as the sandbox, as a file in box/ names
// another (relative to box/ unless absolute); a leading '@' stands for box/'s absolute path, a
// leading '#' for the fixture's (so that absolute paths in and around the box are reachable).
// Whatever the path — "..", links in and out, loops, NULs — what is read must be inside: the file
// outside holds kOutside, and reading it is a sandbox escape, reported as a crash.
int sandbox(const uint8_t* data, size_t size) {
  std::string path(reinterpret_cast<const char*>(data), size);
  if (!path.empty() && path[0] == '@')
    path.replace(0, 1, sandbox_box_dir());
  else if (!path.empty() && path[0] == '#')
    path.replace(0, 1, fixture_dir());
  else if (path.empty() || path[0] != '/')
    path = path_beside(sandbox_box_dir(), path);
  Limits limits = fuzz_limits();
  limits.sandbox = sandbox_box_dir();
  return guarded([&] {
    const std::string text = read_text_file(path, limits);
    if (text == kOutside) {
      std::fprintf(stderr, "sandbox escape: '%s' read the file outside %s\n", path.c_str(),
                   limits.sandbox.c_str());
      std::abort();
    }
  });
}

}  // namespace facet::fuzz
