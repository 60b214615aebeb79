// Scene files are JSON (nlohmann-json), read into a small tree that remembers the line of every
// value and key, so that a wrong type or an unknown key is reported as "scene.json:LINE: ..."
// (SPEC §3). nlohmann 3.11 keeps no positions, so lines are counted by the input iterator.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace facet {

struct JsonNode {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  int line = 0;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonNode> items;                            // kArray
  std::vector<std::pair<std::string, JsonNode>> members;  // kObject, in file order
};

const char* json_kind_name(JsonNode::Kind kind);

// Parses `text`; throws InputError("FILE:LINE: ...") for a syntax error, a duplicate key, or
// nesting deeper than kMaxJsonDepth (a hostile file cannot exhaust the stack).
constexpr int kMaxJsonDepth = 64;
JsonNode parse_json(const std::string& text, const std::string& file);

}  // namespace facet
