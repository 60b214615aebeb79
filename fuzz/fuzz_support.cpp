// The fixture every file-naming fuzz target shares: limits and a sandboxed folder of small files.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>
#include <vector>

#include "fuzz_targets.h"
#include "io/image_io.h"

namespace facet::fuzz {
namespace {

namespace fs = std::filesystem;

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// 2×2 uncompressed true-colour TGA, bottom-left origin.
std::string tiny_tga() {
  std::string tga(18, '\0');
  tga[2] = 2;    // true colour
  tga[12] = 2;   // width
  tga[14] = 2;   // height
  tga[16] = 24;  // bits per pixel
  tga += std::string("\x00\x00\xff\x00\xff\x00\xff\x00\x00\xff\xff\xff", 12);
  return tga;
}

class Fixture {
 public:
  Fixture() {
    std::error_code ec;
    dir_ = fs::temp_directory_path(ec) / ("facet-fuzz." + std::to_string(getpid()));
    fs::create_directories(dir_, ec);
    write_text(dir_ / "a.mtl",
               "newmtl m\nKd 0.8 0.2 0.2\nKs 0.5 0.5 0.5\nNs 32\nmap_Kd t.tga\nmap_d t.png\n"
               "newmtl n\nd 0.5\nmap_Bump -bm 2 t.png\n");
    write_text(dir_ / "a.obj",
               "mtllib a.mtl\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
               "vt 0 1\nvn 0 0 1\nusemtl m\nf 1/1/1 2/2/1 3/3/1\nusemtl n\nf 1/1 3/3 4/4\n");
    write_text(dir_ / "t.tga", tiny_tga());
    Image8 png;
    png.width = png.height = 2;
    png.channels = 2;
    png.pixels = {0, 255, 128, 0, 255, 128, 64, 255};
    write_png((dir_ / "t.png").string(), png);
    make_sandbox_tree(ec);
    path_ = dir_.string();
  }
  ~Fixture() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  const char* path() const { return path_.c_str(); }

 private:
  // box/ is the sandbox target's folder; outside/ holds the file no path may reach from it. The
  // links are every kind a sandbox must handle: relative and absolute, pointing inside (followed)
  // and outside (refused), a loop, and one that climbs out from a subfolder. The file outside
  // has the same name as the ones inside, so that any escape reads it.
  void make_sandbox_tree(std::error_code& ec) {
    const fs::path box = dir_ / "box", outside = dir_ / "outside";
    fs::create_directories(box / "sub", ec);
    fs::create_directories(outside, ec);
    write_text(box / "in.txt", "inside");
    write_text(box / "sub" / "in.txt", "inside");
    write_text(outside / "in.txt", kOutside);
    fs::create_directory_symlink("sub", box / "link_in", ec);
    fs::create_directory_symlink(box / "sub", box / "link_abs_in", ec);
    fs::create_directory_symlink("../outside", box / "link_out", ec);
    fs::create_directory_symlink(outside, box / "link_abs_out", ec);
    fs::create_directory_symlink("..", box / "sub" / "up", ec);
    fs::create_directory_symlink("../../outside", box / "sub" / "escape", ec);
    fs::create_symlink("../outside/in.txt", box / "file_out", ec);
    fs::create_symlink("in.txt", box / "file_in", ec);
    fs::create_symlink("loop", box / "loop", ec);
  }

  fs::path dir_;
  std::string path_;
};

}  // namespace

const char* fixture_dir() {
  static const Fixture fixture;
  return fixture.path();
}

const char* const kOutside = "outside the sandbox";

std::string sandbox_box_dir() {
  return std::string(fixture_dir()) + "/box";
}

Limits fuzz_limits() {
  Limits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_triangles = 20'000;
  limits.max_texture_dimension = 512;
  limits.max_texture_bytes_total = 4 << 20;
  limits.max_output_dimension = 256;
  limits.max_samples_per_pixel = 16;
  limits.max_frame_bytes = 64 << 20;
  limits.sandbox = fixture_dir();
  return limits;
}

}  // namespace facet::fuzz
