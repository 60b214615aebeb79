// Which glTF parser facet keeps (issue 17, SPEC §7): the parse time of each candidate on the
// same files, the JSON and its buffers read into memory, images left undecoded (every
// candidate hands them to the same decoders afterwards). Built and run by bench/gltf_parsers.sh.
//   tinygltf   Debian's tinygltf 2.7 (libtinygltf.so): JSON to nlohmann's DOM to its Model,
//              buffers loaded, its image loader replaced by one that keeps nothing
//   facet      facet's own JSON tree (src/scene/json_reader.cpp: nlohmann's SAX parser, a line
//              per value, duplicate keys refused) and the buffers read
//   nlohmann   nlohmann's DOM parse and the buffers read: the floor of a reader over nlohmann
//   simdjson   simdjson 3.0's DOM parse and the buffers read
#include <simdjson.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "scene/json_reader.h"

namespace {

std::string read_file(const std::filesystem::path& path) {
  std::string bytes(std::filesystem::file_size(path), '\0');
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file || std::fread(bytes.data(), 1, bytes.size(), file) != bytes.size()) bytes.clear();
  if (file) std::fclose(file);
  return bytes;
}

// The file's external buffers, read as every reader must (data: URIs and GLB chunks aside: the
// measured files have neither).
size_t read_buffers(const std::filesystem::path& gltf, const std::vector<std::string>& uris) {
  size_t bytes = 0;
  for (const std::string& uri : uris) bytes += read_file(gltf.parent_path() / uri).size();
  return bytes;
}

std::vector<std::string> buffer_uris(const nlohmann::json& document) {
  std::vector<std::string> uris;
  for (const auto& buffer : document.value("buffers", nlohmann::json::array()))
    if (buffer.contains("uri")) uris.push_back(buffer["uri"].get<std::string>());
  return uris;
}

bool keep_no_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                   const unsigned char*, int, void*) {
  return true;
}

double median_ms(const std::function<void()>& parse, int runs) {
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    parse();
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  return ms[ms.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int runs = 21;
  std::printf(
      "| file | JSON KB | buffers KB | tinygltf ms | facet tree ms | nlohmann ms | "
      "simdjson ms |\n|---|---:|---:|---:|---:|---:|---:|\n");
  for (int i = 1; i < argc; ++i) {
    const std::filesystem::path path = argv[i];
    const std::string text = read_file(path);
    const std::vector<std::string> uris = buffer_uris(nlohmann::json::parse(text));
    const size_t buffer_bytes = read_buffers(path, uris);

    const double tiny = median_ms(
        [&] {
          tinygltf::TinyGLTF loader;
          loader.SetImageLoader(keep_no_image, nullptr);
          tinygltf::Model model;
          std::string error, warning;
          if (!loader.LoadASCIIFromFile(&model, &error, &warning, path.string()))
            std::fprintf(stderr, "tinygltf: %s: %s\n", path.c_str(), error.c_str());
        },
        runs);
    const double facet_tree = median_ms(
        [&] {
          const std::string json = read_file(path);
          facet::parse_json(json, path.string());
          read_buffers(path, uris);
        },
        runs);
    const double dom = median_ms(
        [&] {
          const std::string json = read_file(path);
          const nlohmann::json document = nlohmann::json::parse(json);
          read_buffers(path, buffer_uris(document));
        },
        runs);
    simdjson::dom::parser parser;
    const double simd = median_ms(
        [&] {
          const simdjson::padded_string json = simdjson::padded_string::load(path.string());
          simdjson::dom::element document = parser.parse(json);
          (void)document;
          read_buffers(path, uris);
        },
        runs);
    std::printf("| %s | %.0f | %.0f | %.2f | %.2f | %.2f | %.2f |\n", path.filename().c_str(),
                text.size() / 1024.0, buffer_bytes / 1024.0, tiny, facet_tree, dom, simd);
  }
}
