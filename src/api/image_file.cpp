#include "facet/image_file.h"

#include <algorithm>
#include <filesystem>

#include "core/diagnostics.h"
#include "io/image_io.h"

namespace facet {

void check_output_path(const std::string& path, std::initializer_list<const char*> extensions) {
  std::string extension = std::filesystem::path(path).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  std::string list;
  for (const char* allowed : extensions) {
    if (extension == allowed) return;
    list += std::string(list.empty() ? "" : " or ") + allowed;
  }
  throw InputError(path, 0, "unsupported output type (expected " + list + ")");
}

namespace {

std::vector<uint8_t> png_rgba(const std::string& path, int width, int height, const uint8_t* rgba,
                              int level) {
  Image8 image;
  image.width = width;
  image.height = height;
  image.channels = 4;
  image.pixels.assign(rgba, rgba + size_t(width) * height * 4);
  return encode_png(path, image, level);
}

}  // namespace

void write_png_rgba(const std::string& path, int width, int height, const uint8_t* rgba,
                    int level) {
  write_file_atomically(path, png_rgba(path, width, height, rgba, level));
}

void write_float_file(const std::string& path, int width, int height, int channels,
                      const float* pixels) {
  write_float_image(path, width, height, channels, pixels);
}

OutputFiles::~OutputFiles() {
  std::error_code ec;
  for (const auto& [temporary, target] : pending_) std::filesystem::remove(temporary, ec);
}

void OutputFiles::add_png_rgba(const std::string& path, int width, int height, const uint8_t* rgba,
                               int level) {
  pending_.emplace_back(write_temporary(path, png_rgba(path, width, height, rgba, level)), path);
}

void OutputFiles::add_float_file(const std::string& path, int width, int height, int channels,
                                 const float* pixels) {
  pending_.emplace_back(
      write_temporary(path, encode_float_image(path, width, height, channels, pixels)), path);
}

void OutputFiles::commit() {
  while (!pending_.empty()) {
    const auto [temporary, target] = pending_.front();
    pending_.erase(pending_.begin());
    commit_temporary(temporary, target);
  }
}

}  // namespace facet
