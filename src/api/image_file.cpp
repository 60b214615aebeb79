#include "facet/image_file.h"

#include <algorithm>
#include <filesystem>
#include <type_traits>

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

void check_output_path(const std::string& path, Aov aov) {
  switch (aov) {
    case Aov::kColor:
      return check_output_path(path, {".png"});
    case Aov::kUv:
      return check_output_path(path, {".npy"});
    case Aov::kObjectId:
    case Aov::kMaterialId:
    case Aov::kTriangleId:
      return check_output_path(path, {".npy", ".png"});
    default:
      return check_output_path(path, {".npy", ".pfm"});
  }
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

// Output `aov` of `frame`, encoded as `path`'s extension says.
std::vector<uint8_t> encode_output(const std::string& path, const Framebuffer& frame, Aov aov,
                                   int png_level) {
  const int w = frame.width, h = frame.height;
  return visit_output(frame, aov, [&](const auto& values, int channels) {
    using Value = typename std::decay_t<decltype(values)>::value_type;
    if (values.size() != size_t(w) * h * channels)
      throw std::invalid_argument("the frame holds no " + std::string(enum_name(aov)));
    if constexpr (std::is_same_v<Value, uint8_t>)
      return png_rgba(path, w, h, values.data(), png_level);
    else if constexpr (std::is_same_v<Value, float>)
      return encode_float_image(path, w, h, channels, values.data());
    else
      return encode_id_image(path, w, h, values.data(), png_level);
  });
}

}  // namespace

void write_png_rgba(const std::string& path, int width, int height, const uint8_t* rgba,
                    int level) {
  write_file_atomically(path, png_rgba(path, width, height, rgba, level));
}

void write_id_png(const std::string& path, int width, int height, const int32_t* ids, int level) {
  check_output_path(path, {".png"});
  write_file_atomically(path, encode_id_image(path, width, height, ids, level));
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

void OutputFiles::add_output(const std::string& path, const Framebuffer& frame, Aov aov,
                             int png_level) {
  check_output_path(path, aov);
  pending_.emplace_back(write_temporary(path, encode_output(path, frame, aov, png_level)), path);
}

void OutputFiles::commit() {
  while (!pending_.empty()) {
    const auto [temporary, target] = pending_.front();
    pending_.erase(pending_.begin());
    commit_temporary(temporary, target);
  }
}

}  // namespace facet
