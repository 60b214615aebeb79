// Scene files are JSON (nlohmann-json), read into a small tree that remembers the line of every
// value and key, so that a wrong type or an unknown key is reported as "scene.json:LINE: ..."
// (SPEC §3). nlohmann 3.11 keeps no positions, so lines are counted by the input iterator.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "facet/facet.h"

namespace facet {

struct JsonMember;

struct JsonNode {
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  Kind kind = Kind::kNull;
  int line = 0;
  bool boolean = false;
  double number = 0;
  std::string string;
  std::vector<JsonNode> items;      // kArray
  std::vector<JsonMember> members;  // kObject, in file order
};

// One key and its value. A struct rather than std::pair, which (unlike std::vector) cannot name
// the still-incomplete JsonNode inside JsonNode itself: libstdc++ with clang refuses it.
struct JsonMember {
  JsonMember(std::string key, JsonNode value) : first(std::move(key)), second(std::move(value)) {}
  std::string first;
  JsonNode second;
};

const char* json_kind_name(JsonNode::Kind kind);

// Parses `text`; throws InputError("FILE:LINE: ...") for a syntax error or a duplicate key, and
// LimitError for nesting deeper than kMaxJsonDepth (a hostile file cannot exhaust the stack) or
// more than max_values values (Limits::max_json_values: each node costs ~100 bytes, and a 2 GiB
// file of "[0,0,0,..." would otherwise become a tree of 100 GiB; a real scene has a few
// thousand).
constexpr int kMaxJsonDepth = 64;
JsonNode parse_json(const std::string& text, const std::string& file,
                    uint64_t max_values = Limits{}.max_json_values);

}  // namespace facet
