#include "support/test_support.h"

#include <cstdlib>
#include <filesystem>

namespace facet::test {

std::string shared_path(const std::string& relative) {
  return std::string(FACET_SHARED_DIR) + "/" + relative;
}

bool assets_available() { return std::filesystem::is_directory(shared_path("assets")); }

bool assets_required() {
  const char* value = std::getenv("FACET_REQUIRE_ASSETS");
  return value && std::string(value) == "1";
}

std::string scratch_dir(const std::string& test_name) {
  std::filesystem::path dir = std::filesystem::path(FACET_BINARY_DIR) / "test_scratch" / test_name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace facet::test
