// STL parser: decides binary or ASCII by the size rule, then reads the facets, welding their
// corners into shared positions through an open-addressing table keyed by the coordinates' bits.
#include "io/stl_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstring>
#include <vector>

#include "io/image_io.h"
#include "io/text_tokens.h"

namespace facet {
namespace {

constexpr size_t kHeaderBytes = 80;
constexpr size_t kBinaryPreamble = kHeaderBytes + 4;  // the header and the facet count
constexpr size_t kFacetBytes = 50;  // normal, 3 vertices (12 floats), a 16-bit attribute word
// The shortest ASCII facet ("facet normal 0 0 0\nouter loop\nvertex 0 0 0\n" ×3 "endloop\n
// endfacet\n" is 86 bytes): what the corner arrays are reserved from, before the limit bounds it.
constexpr size_t kMinAsciiFacetBytes = 80;

uint32_t load_u32_le(const unsigned char* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

float load_f32_le(const unsigned char* p) {
  const uint32_t bits = load_u32_le(p);
  float value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Shared positions by exact bit pattern: +0 and -0 stay apart, as do NaNs (which are refused
// before they get here). The table holds indices into model.positions, so it costs 4 bytes a
// slot, at most half full.
class Welder {
 public:
  Welder(std::vector<glm::vec3>& positions, size_t expected) : positions_(positions) {
    reserve(expected);
  }

  // Sizes the table for `expected` positions, before the first is added.
  void reserve(size_t expected) {
    size_t capacity = 16;
    while (capacity < 2 * expected) capacity *= 2;
    slots_.assign(capacity, -1);
  }

  // Asks for the slot where `p` will be looked up: a table larger than the cache costs a
  // memory round trip per corner, which a prefetch a few facets ahead overlaps with the work.
  void prefetch(const unsigned char* p) const {
    uint32_t bits[3];
    std::memcpy(bits, p, sizeof bits);
    __builtin_prefetch(&slots_[hash(bits) & (slots_.size() - 1)]);
  }

  int add(const glm::vec3& p) {
    uint32_t bits[3];
    std::memcpy(bits, &p, sizeof bits);
    size_t mask = slots_.size() - 1;
    for (size_t i = hash(bits) & mask;; i = (i + 1) & mask) {
      const int32_t slot = slots_[i];
      if (slot < 0) break;
      if (std::memcmp(&positions_[size_t(slot)], bits, sizeof bits) == 0) return slot;
    }
    const int index = int(positions_.size());
    positions_.push_back(p);
    if (2 * positions_.size() > slots_.size()) {
      grow();
    } else {
      insert(bits, index);
    }
    return index;
  }

 private:
  static size_t hash(const uint32_t bits[3]) {
    uint64_t h = (uint64_t(bits[0]) << 32 | bits[1]) * 0x9E3779B97F4A7C15ull;
    h ^= (h >> 29) ^ (uint64_t(bits[2]) * 0xC2B2AE3D27D4EB4Full);
    h *= 0xBF58476D1CE4E5B9ull;
    return size_t(h ^ (h >> 31));
  }

  void insert(const uint32_t bits[3], int index) {
    const size_t mask = slots_.size() - 1;
    size_t i = hash(bits) & mask;
    while (slots_[i] >= 0) i = (i + 1) & mask;
    slots_[i] = index;
  }

  void grow() {
    slots_.assign(slots_.size() * 2, -1);
    for (size_t k = 0; k < positions_.size(); ++k) {
      uint32_t bits[3];
      std::memcpy(bits, &positions_[k], sizeof bits);
      insert(bits, int(k));
    }
  }

  std::vector<glm::vec3>& positions_;
  std::vector<int32_t> slots_;
};

void add_triangle(MeshFile& model, Welder& welder, const glm::vec3 (&corner)[3]) {
  for (const glm::vec3& p : corner) {
    MeshCorner c;
    c.position = welder.add(p);
    model.corners.push_back(c);
  }
}

void finish(MeshFile& model, int solids) {
  model.triangle_material.assign(model.corners.size() / 3, -1);
  model.object_count = model.corners.empty() ? 0 : std::max(solids, 1);
}

std::string facet_limit_message(uint64_t facets, const Limits& limits) {
  return fmt::format("{} facets, over the triangle limit of {}", facets, limits.max_triangles);
}

MeshFile parse_binary(std::string_view bytes, const std::string& path, const Limits& limits) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const uint32_t count = load_u32_le(data + kHeaderBytes);
  if (count > limits.max_triangles) throw LimitError(path, 0, facet_limit_message(count, limits));
  if (uint64_t(count) * 3 > uint64_t(INT_MAX))
    throw LimitError(path, 0, fmt::format("{} facets, more corners than facet indexes", count));
  MeshFile model;
  model.corners.reserve(size_t(count) * 3);
  // Closed meshes share each position among about six corners; the table grows if not.
  model.positions.reserve(size_t(count) / 2 + 3);
  Welder welder(model.positions, size_t(count) / 2 + 3);
  constexpr uint32_t kPrefetchAhead = 8;  // facets
  for (uint32_t i = 0; i < count; ++i) {
    const unsigned char* facet = data + kBinaryPreamble + size_t(i) * kFacetBytes;
    if (i + kPrefetchAhead < count)
      for (int k = 0; k < 3; ++k)
        welder.prefetch(facet + kPrefetchAhead * kFacetBytes + 12 * (k + 1));
    glm::vec3 corner[3];
    for (int k = 0; k < 3; ++k) {
      const unsigned char* v = facet + 12 * (k + 1);  // after the normal
      corner[k] = glm::vec3(load_f32_le(v), load_f32_le(v + 4), load_f32_le(v + 8));
      if (!std::isfinite(corner[k].x) || !std::isfinite(corner[k].y) || !std::isfinite(corner[k].z))
        throw InputError(path, 0,
                         fmt::format("facet {}: vertex {} ({}, {}, {}) is not finite", i, k,
                                     corner[k].x, corner[k].y, corner[k].z));
    }
    add_triangle(model, welder, corner);
  }
  finish(model, 1);
  return model;
}

// Where the text begins: after a UTF-8 byte order mark and leading whitespace.
size_t text_start(std::string_view bytes) {
  size_t i = bytes.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;
  while (i < bytes.size() && (text::is_blank(bytes[i]) || bytes[i] == '\n')) ++i;
  return i;
}

bool begins_with_solid(std::string_view bytes) {
  const size_t i = text_start(bytes);
  return bytes.size() - i >= 5 && text::iequals(bytes.substr(i, 5), "solid");
}

class AsciiParser {
 public:
  AsciiParser(std::string_view text, const std::string& path, const Limits& limits)
      : text_(text), path_(path), limits_(limits), welder_(model_.positions, 0) {}

  MeshFile run() {
    const uint64_t most =
        std::min<uint64_t>(text_.size() / kMinAsciiFacetBytes, limits_.max_triangles);
    model_.corners.reserve(size_t(most) * 3);
    // As for binary STL: about six corners to a position in a closed mesh.
    model_.positions.reserve(size_t(most) / 2 + 3);
    welder_.reserve(size_t(most) / 2 + 3);
    text::Lines lines(text_, text_.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0, 1);
    std::string_view line;
    while (lines.next(line, line_)) statement(line);
    if (state_ != State::kBetweenSolids) {
      line_ = lines.next_number() - 1;
      fail(fmt::format("the file ends inside {} (truncated?)",
                       state_ == State::kInSolid ? "a solid, before its 'endsolid'" : "a facet"));
    }
    finish(model_, solids_);
    return std::move(model_);
  }

 private:
  enum class State { kBetweenSolids, kInSolid, kFacet, kLoop, kLoopDone };

  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_, line_, message);
  }

  void expect_end(std::string_view rest, std::string_view after) const {
    const std::string_view extra = text::next_token(rest);
    if (!extra.empty()) fail(fmt::format("unexpected '{}' after '{}'", extra, after));
  }

  // Exactly three numbers; `finite` for vertices (normals are not used, and exporters write
  // "nan" ones for degenerate facets).
  glm::vec3 three_numbers(std::string_view rest, std::string_view what, bool finite) const {
    double v[3];
    int n = 0;
    for (std::string_view token = text::next_token(rest); !token.empty();
         token = text::next_token(rest)) {
      if (n == 3) fail(fmt::format("'{}' takes 3 numbers, this line has more", what));
      if (!text::parse_real(token, v[n])) fail(fmt::format("'{}' is not a number", token));
      if (finite && !std::isfinite(v[n])) fail(fmt::format("'{}' is not a finite number", token));
      if (finite && std::fabs(v[n]) > double(FLT_MAX))
        fail(fmt::format("'{}' is beyond the range of a float (±3.4e38)", token));
      ++n;
    }
    if (n != 3) fail(fmt::format("'{}' takes 3 numbers, this line has {}", what, n));
    return glm::vec3(float(v[0]), float(v[1]), float(v[2]));
  }

  [[noreturn]] void unexpected(std::string_view keyword, std::string_view expected) const {
    fail(fmt::format("expected {}, found '{}'", expected, keyword));
  }

  void statement(std::string_view rest) {
    const std::string_view keyword = text::next_token(rest);
    if (keyword.empty()) return;
    switch (state_) {
      case State::kBetweenSolids:
        if (!text::iequals(keyword, "solid")) unexpected(keyword, "'solid' or the end of the file");
        ++solids_;  // the rest of the line is the solid's name
        state_ = State::kInSolid;
        return;
      case State::kInSolid:
        if (text::iequals(keyword, "endsolid")) {
          state_ = State::kBetweenSolids;  // a name may follow, and need not match
          return;
        }
        if (!text::iequals(keyword, "facet")) unexpected(keyword, "'facet' or 'endsolid'");
        if (!text::iequals(text::next_token(rest), "normal"))
          fail("'facet' must be followed by 'normal'");
        three_numbers(rest, "facet normal", false);
        state_ = State::kFacet;
        return;
      case State::kFacet:
        if (!text::iequals(keyword, "outer") || !text::iequals(text::next_token(rest), "loop"))
          unexpected(keyword, "'outer loop'");
        expect_end(rest, "outer loop");
        state_ = State::kLoop;
        vertices_ = 0;
        return;
      case State::kLoop:
        if (text::iequals(keyword, "vertex")) {
          if (vertices_ == 3) fail("a loop with more than 3 vertices (STL facets are triangles)");
          corner_[vertices_++] = three_numbers(rest, "vertex", true);
          return;
        }
        if (!text::iequals(keyword, "endloop")) {
          if (vertices_ == 3) unexpected(keyword, "'endloop' after the third vertex");
          unexpected(keyword, "'vertex' or 'endloop'");
        }
        if (vertices_ < 3)
          fail(fmt::format("'endloop' after {} vertices: a facet needs 3", vertices_));
        expect_end(rest, "endloop");
        state_ = State::kLoopDone;
        return;
      case State::kLoopDone:
        if (!text::iequals(keyword, "endfacet")) unexpected(keyword, "'endfacet'");
        expect_end(rest, "endfacet");
        if (model_.corners.size() / 3 >= limits_.max_triangles)
          throw LimitError(
              path_, line_,
              fmt::format("more than {} facets, over the triangle limit", limits_.max_triangles));
        if (model_.corners.size() + 3 > size_t(INT_MAX)) fail("more corners than facet indexes");
        add_triangle(model_, welder_, corner_);
        state_ = State::kInSolid;
        return;
    }
  }

  std::string_view text_;
  const std::string& path_;
  const Limits& limits_;
  MeshFile model_;
  Welder welder_;
  State state_ = State::kBetweenSolids;
  glm::vec3 corner_[3];
  int vertices_ = 0;
  int solids_ = 0;
  int line_ = 0;
};

// Bytes no text file holds (NUL and the C0 controls other than tab, LF, VT, FF, CR, ESC).
bool has_binary_bytes(std::string_view bytes) {
  for (char c : bytes) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 && u != '\t' && u != '\n' && u != '\v' && u != '\f' && u != '\r' && u != 0x1B)
      return true;
  }
  return false;
}

std::string binary_rule(std::string_view bytes) {
  if (bytes.size() < kBinaryPreamble)
    return fmt::format("binary STL (84 + 50 × N bytes; this file has only {} bytes)", bytes.size());
  const uint32_t count =
      load_u32_le(reinterpret_cast<const unsigned char*>(bytes.data()) + kHeaderBytes);
  return fmt::format(
      "binary STL (84 + 50 × N bytes; this file has N = {} facets declared, which needs {} bytes, "
      "but {} bytes)",
      count, kBinaryPreamble + uint64_t(count) * kFacetBytes, bytes.size());
}

}  // namespace

MeshFile parse_stl(std::string_view bytes, const std::string& path, const Limits& limits,
                   Diagnostics& /*diagnostics: STL has nothing to warn about*/) {
  if (bytes.empty()) throw InputError(path, 0, "empty file (neither ASCII nor binary STL)");
  if (bytes.size() >= kBinaryPreamble) {
    const uint32_t count =
        load_u32_le(reinterpret_cast<const unsigned char*>(bytes.data()) + kHeaderBytes);
    if (bytes.size() == kBinaryPreamble + uint64_t(count) * kFacetBytes)
      return parse_binary(bytes, path, limits);
  }
  if (!begins_with_solid(bytes))
    throw InputError(path, 0, "neither ASCII STL (no 'solid') nor " + binary_rule(bytes));
  try {
    return AsciiParser(bytes, path, limits).run();
  } catch (const LimitError&) {
    throw;
  } catch (const InputError& error) {
    // A binary file whose header begins with "solid" but whose size is off (truncated, or
    // padded) fails as text somewhere in its first lines: say both why it is not text and why
    // it is not binary.
    if (!has_binary_bytes(bytes)) throw;
    throw InputError(std::string(error.what()) +
                     "; the file begins with 'solid' but holds "
                     "binary bytes, and is not " +
                     binary_rule(bytes) + " either");
  }
}

MeshFile load_stl(const std::string& path, const Limits& limits, Diagnostics& diagnostics) {
  const std::vector<uint8_t> bytes = read_file(path, limits);
  return parse_stl(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                   path, limits, diagnostics);
}

}  // namespace facet
