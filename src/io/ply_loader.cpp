// PLY parser: reads the header into a table of elements and properties, checks before anything
// is allocated that the declared records can fit in the bytes that follow it, then reads every
// record through one of two readers (ASCII tokens on one line per record, or binary values of
// either byte order) with one set of rules for what each property means.
#include "io/ply_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cfloat>
#include <climits>
#include <cmath>
#include <cstring>
#include <optional>
#include <vector>

#include "core/srgb.h"
#include "io/image_io.h"
#include "io/polygon_triangulation.h"
#include "io/text_tokens.h"

namespace facet {
namespace {

// The header is a few hundred bytes in every real file; a bound keeps a file with no end_header
// (or a binary blob named .ply) from being scanned line by line to its end.
constexpr size_t kMaxHeaderBytes = 64 * 1024;

enum class PlyType : uint8_t {
  kInt8,
  kUint8,
  kInt16,
  kUint16,
  kInt32,
  kUint32,
  kFloat32,
  kFloat64
};

struct TypeName {
  std::string_view name;
  PlyType type;
};
// Both spellings of PLY 1.0 (the original names and the sized ones most writers use now).
constexpr TypeName kTypeNames[] = {
    {"char", PlyType::kInt8},      {"int8", PlyType::kInt8},       {"uchar", PlyType::kUint8},
    {"uint8", PlyType::kUint8},    {"short", PlyType::kInt16},     {"int16", PlyType::kInt16},
    {"ushort", PlyType::kUint16},  {"uint16", PlyType::kUint16},   {"int", PlyType::kInt32},
    {"int32", PlyType::kInt32},    {"uint", PlyType::kUint32},     {"uint32", PlyType::kUint32},
    {"float", PlyType::kFloat32},  {"float32", PlyType::kFloat32}, {"double", PlyType::kFloat64},
    {"float64", PlyType::kFloat64}};

std::optional<PlyType> find_type(std::string_view name) {
  for (const TypeName& t : kTypeNames)
    if (t.name == name) return t.type;
  return std::nullopt;
}

std::string_view type_name(PlyType type) {
  constexpr std::string_view kNames[] = {"char", "uchar", "short", "ushort",
                                         "int",  "uint",  "float", "double"};
  return kNames[int(type)];
}

size_t type_size(PlyType type) {
  constexpr size_t kSizes[] = {1, 1, 2, 2, 4, 4, 4, 8};
  return kSizes[int(type)];
}

bool is_integer(PlyType type) {
  return type < PlyType::kFloat32;
}

int64_t type_min(PlyType type) {
  constexpr int64_t kMin[] = {INT8_MIN, 0, INT16_MIN, 0, INT32_MIN, 0};
  return kMin[int(type)];
}

int64_t type_max(PlyType type) {
  constexpr int64_t kMax[] = {INT8_MAX, UINT8_MAX, INT16_MAX, UINT16_MAX, INT32_MAX, UINT32_MAX};
  return kMax[int(type)];
}

// What the loader does with a property. The vertex roles index Vertex::value.
enum class Role : uint8_t {
  kSkip,
  kX,
  kY,
  kZ,
  kNx,
  kNy,
  kNz,
  kU,
  kV,
  kRed,
  kGreen,
  kBlue,
  kIndices  // the face's corner list
};
constexpr int kVertexValues = int(Role::kBlue);

// The vertex property names facet reads, by group; the first complete group of each kind wins.
constexpr std::array<std::string_view, 3> kPositionNames = {"x", "y", "z"};
constexpr std::array<std::string_view, 3> kNormalNames = {"nx", "ny", "nz"};
constexpr std::array<std::array<std::string_view, 2>, 4> kUvNames = {
    {{"u", "v"}, {"s", "t"}, {"texture_u", "texture_v"}, {"texture_s", "texture_t"}}};
constexpr std::array<std::array<std::string_view, 3>, 3> kColorNames = {
    {{"red", "green", "blue"}, {"r", "g", "b"}, {"diffuse_red", "diffuse_green", "diffuse_blue"}}};

struct Property {
  std::string name;
  PlyType type = PlyType::kFloat32;  // a list's item type
  bool list = false;
  PlyType count_type = PlyType::kUint8;
  Role role = Role::kSkip;
  int line = 0;
};

struct Element {
  std::string name;
  uint64_t count = 0;
  int line = 0;
  std::vector<Property> properties;

  bool fixed_size() const {
    return std::none_of(properties.begin(), properties.end(),
                        [](const Property& p) { return p.list; });
  }
  // The bytes of one binary record, when fixed_size().
  uint64_t record_bytes() const {
    uint64_t bytes = 0;
    for (const Property& p : properties) bytes += type_size(p.type);
    return bytes;
  }
};

enum class Format { kAscii, kBinaryLittleEndian, kBinaryBigEndian };

struct Header {
  Format format = Format::kAscii;
  std::vector<Element> elements;
  size_t data_offset = 0;  // the first byte after end_header's line end
  int data_line = 0;       // the number of the first line after the header
  int end_line = 0;        // end_header's line
};

uint64_t saturating_multiply(uint64_t a, uint64_t b) {
  uint64_t product = 0;
  return __builtin_mul_overflow(a, b, &product) ? UINT64_MAX : product;
}

uint64_t saturating_add(uint64_t a, uint64_t b) {
  return a > UINT64_MAX - b ? UINT64_MAX : a + b;
}

class HeaderParser {
 public:
  HeaderParser(std::string_view bytes, const std::string& path) : bytes_(bytes), path_(path) {}

  Header parse() {
    if (bytes_.empty()) throw InputError(path_, 0, "empty file, not a PLY file");
    const std::string_view window = bytes_.substr(0, std::min(bytes_.size(), kMaxHeaderBytes));
    text::Lines lines(window, 0, 1);
    std::string_view line;
    int number = 0;
    lines.next(line, number);
    std::string_view magic_rest = line;
    if (text::next_token(magic_rest) != "ply" || !text::next_token(magic_rest).empty() ||
        line.substr(0, 3) != "ply")
      throw InputError(path_, 1, "not a PLY file (it does not begin with the line 'ply')");
    bool have_format = false;
    while (lines.next(line, number)) {
      // A line that runs into the window's end without its line end is cut: the header is
      // longer than the bound (or has no end_header at all).
      if (lines.position() == window.data() + window.size() && window.size() < bytes_.size() &&
          window.back() != '\n')
        break;
      line_ = number;
      std::string_view rest = line;
      const std::string_view keyword = text::next_token(rest);
      if (keyword.empty() || keyword == "comment" || keyword == "obj_info") continue;
      if (keyword == "format") {
        if (have_format) fail("a second format line");
        format(rest);
        have_format = true;
      } else if (keyword == "element") {
        element(rest);
      } else if (keyword == "property") {
        property(rest);
      } else if (keyword == "end_header") {
        expect_end(rest, "end_header");
        if (!have_format) fail("the header has no format line");
        header_.data_offset = size_t(lines.position() - bytes_.data());
        header_.data_line = lines.next_number();
        header_.end_line = number;
        return std::move(header_);
      } else {
        fail(fmt::format("unknown header keyword '{}'", keyword));
      }
    }
    if (bytes_.size() > kMaxHeaderBytes)
      throw InputError(path_, 0,
                       fmt::format("no end_header in the first {} bytes: the header is too long "
                                   "or the file is not PLY",
                                   kMaxHeaderBytes));
    throw InputError(path_, number, "the file ends inside the header (no end_header)");
  }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_, line_, message);
  }

  void expect_end(std::string_view rest, std::string_view what) const {
    const std::string_view extra = text::next_token(rest);
    if (!extra.empty()) fail(fmt::format("unexpected '{}' after {}", extra, what));
  }

  void format(std::string_view rest) {
    const std::string_view name = text::next_token(rest);
    const std::string_view version = text::next_token(rest);
    if (name == "ascii") {
      header_.format = Format::kAscii;
    } else if (name == "binary_little_endian") {
      header_.format = Format::kBinaryLittleEndian;
    } else if (name == "binary_big_endian") {
      header_.format = Format::kBinaryBigEndian;
    } else {
      fail(
          fmt::format("unknown format '{}' (expected ascii, binary_little_endian or "
                      "binary_big_endian)",
                      name));
    }
    if (version != "1.0")
      fail(fmt::format("unsupported PLY version '{}' (facet reads 1.0)", version));
    expect_end(rest, "the format version");
  }

  void element(std::string_view rest) {
    Element element;
    element.name = std::string(text::next_token(rest));
    const std::string_view count = text::next_token(rest);
    if (element.name.empty() || count.empty()) fail("an element line needs a name and a count");
    const auto [end, error] =
        std::from_chars(count.data(), count.data() + count.size(), element.count);
    if (error != std::errc() || end != count.data() + count.size())
      fail(fmt::format("element count '{}' is not a whole number from 0 to 2^64-1", count));
    expect_end(rest, "the element count");
    if (element.name == "vertex" || element.name == "face") {
      for (const Element& e : header_.elements)
        if (e.name == element.name) fail(fmt::format("a second '{}' element", element.name));
    }
    element.line = line_;
    header_.elements.push_back(std::move(element));
  }

  PlyType type(std::string_view name) const {
    if (name.empty()) fail("a property line needs a type and a name");
    const std::optional<PlyType> type = find_type(name);
    if (!type) fail(fmt::format("unknown property type '{}'", name));
    return *type;
  }

  void property(std::string_view rest) {
    if (header_.elements.empty()) fail("a property before any element");
    Property property;
    property.line = line_;
    std::string_view first = text::next_token(rest);
    if (first == "list") {
      property.list = true;
      property.count_type = type(text::next_token(rest));
      if (!is_integer(property.count_type))
        fail(fmt::format("a list count must be of an integer type, not {}",
                         type_name(property.count_type)));
      first = text::next_token(rest);
    }
    property.type = type(first);
    property.name = std::string(text::next_token(rest));
    if (property.name.empty()) fail("a property line needs a type and a name");
    expect_end(rest, "the property name");
    Element& element = header_.elements.back();
    for (const Property& p : element.properties)
      if (p.name == property.name)
        fail(fmt::format("property '{}' declared twice in element '{}'", p.name, element.name));
    element.properties.push_back(std::move(property));
  }

  std::string_view bytes_;
  const std::string& path_;
  Header header_;
  int line_ = 1;
};

// ---------------------------------------------------------------------------------------------
// The two readers. Both read one record at a time (begin/end) and name it in their errors:
// ASCII by its line, binary by its element and 0-based index.

class Location {
 public:
  explicit Location(const std::string& path) : path_(path) {}
  void at(const Element& element, uint64_t index, int line) {
    element_ = &element;
    index_ = index;
    line_ = line;
  }
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(path_, line_, fmt::format("{} {}: {}", element_->name, index_, message));
  }
  [[noreturn]] void over_limit(const std::string& message) const {
    throw LimitError(path_, line_, fmt::format("{} {}: {}", element_->name, index_, message));
  }
  const std::string& path() const { return path_; }

 private:
  const std::string& path_;
  const Element* element_ = nullptr;
  uint64_t index_ = 0;
  int line_ = 0;
};

class BinaryReader {
 public:
  BinaryReader(std::string_view bytes, size_t offset, bool big_endian, const std::string& path)
      : p_(reinterpret_cast<const uint8_t*>(bytes.data()) + offset),
        end_(reinterpret_cast<const uint8_t*>(bytes.data()) + bytes.size()),
        big_endian_(big_endian),
        where_(path) {}

  void begin(const Element& element, uint64_t index) { where_.at(element, index, 0); }
  void end() {}
  const Location& where() const { return where_; }

  double real(PlyType type) {
    const uint64_t bits = load(type_size(type));
    switch (type) {
      case PlyType::kFloat32: {
        const uint32_t narrow = uint32_t(bits);
        float value;
        std::memcpy(&value, &narrow, sizeof value);
        return value;
      }
      case PlyType::kFloat64: {
        double value;
        std::memcpy(&value, &bits, sizeof value);
        return value;
      }
      default:
        return double(extend(type, bits));
    }
  }

  // An integer-typed value (the header checked the type).
  int64_t integer(PlyType type) { return extend(type, load(type_size(type))); }

  void skip(PlyType type) { advance(type_size(type)); }

  uint64_t list_count(const Property& property) {
    const int64_t count = integer(property.count_type);
    if (count < 0) where_.fail(fmt::format("list count {} is negative", count));
    return uint64_t(count);
  }

  void skip_items(const Property& property, uint64_t count) {
    const uint64_t size = type_size(property.type);
    if (count > remaining() / size)
      where_.fail(fmt::format("a list of {} {}s needs {} bytes, only {} are left (truncated)",
                              count, type_name(property.type), saturating_multiply(count, size),
                              remaining()));
    p_ += count * size;
  }

  void skip_list(const Property& property) { skip_items(property, list_count(property)); }

  // A whole element without lists in one step.
  void skip_fixed(const Element& element) {
    const uint64_t size = element.record_bytes();
    if (size == 0) return;
    if (element.count > remaining() / size) {
      begin(element, remaining() / size);
      where_.fail(
          fmt::format("the file ends inside this record ({} bytes of {} {} records of {} "
                      "bytes are left: truncated)",
                      remaining(), element.count, element.name, size));
    }
    p_ += element.count * size;
  }

  uint64_t remaining() const { return uint64_t(end_ - p_); }

 private:
  void advance(size_t n) {
    if (remaining() < n) where_.fail("the file ends inside this record (truncated)");
    p_ += n;
  }

  uint64_t load(size_t n) {
    if (remaining() < n) where_.fail("the file ends inside this record (truncated)");
    uint64_t bits = 0;
    if (big_endian_) {
      for (size_t i = 0; i < n; ++i) bits = bits << 8 | p_[i];
    } else {
      for (size_t i = 0; i < n; ++i) bits |= uint64_t(p_[i]) << (8 * i);
    }
    p_ += n;
    return bits;
  }

  static int64_t extend(PlyType type, uint64_t bits) {
    switch (type) {
      case PlyType::kInt8:
        return int8_t(uint8_t(bits));
      case PlyType::kInt16:
        return int16_t(uint16_t(bits));
      case PlyType::kInt32:
        return int32_t(uint32_t(bits));
      default:
        return int64_t(bits);  // unsigned types, zero-extended
    }
  }

  const uint8_t* p_;
  const uint8_t* end_;
  bool big_endian_;
  Location where_;
};

class AsciiReader {
 public:
  AsciiReader(std::string_view bytes, const Header& header, const std::string& path)
      : lines_(bytes, header.data_offset, header.data_line), where_(path) {}

  // One record is one line.
  void begin(const Element& element, uint64_t index) {
    std::string_view line;
    int number = 0;
    if (!lines_.next(line, number)) {
      where_.at(element, index, lines_.next_number());
      where_.fail(fmt::format("the file ends after {} of the {} {} records (truncated)", index,
                              element.count, element.name));
    }
    where_.at(element, index, number);
    rest_ = line;
  }

  void end() {
    const std::string_view extra = text::next_token(rest_);
    if (!extra.empty())
      where_.fail(fmt::format("'{}' after the last value the header declares", extra));
  }

  const Location& where() const { return where_; }

  double real(PlyType type) {
    if (is_integer(type)) return double(integer(type));
    const std::string_view token = next();
    double value = 0.0;
    if (!text::parse_real(token, value)) where_.fail(fmt::format("'{}' is not a number", token));
    return value;
  }

  int64_t integer(PlyType type) {
    const std::string_view token = next();
    int64_t value = 0;
    if (!text::parse_integer(token, value))
      where_.fail(fmt::format("'{}' is not a whole number ({} expected)", token, type_name(type)));
    if (value < type_min(type) || value > type_max(type))
      where_.fail(fmt::format("{} is out of the range of a {}", value, type_name(type)));
    return value;
  }

  void skip(PlyType type) { real(type); }

  uint64_t list_count(const Property& property) {
    const int64_t count = integer(property.count_type);
    if (count < 0) where_.fail(fmt::format("list count {} is negative", count));
    return uint64_t(count);
  }

  // Each item is read (and checked): there is no way to step over a list of text numbers.
  void skip_items(const Property& property, uint64_t count) {
    for (uint64_t i = 0; i < count; ++i) skip(property.type);
  }

  void skip_list(const Property& property) { skip_items(property, list_count(property)); }

  void skip_fixed(const Element& element) {
    for (uint64_t r = 0; r < element.count; ++r) {
      begin(element, r);
      for (const Property& p : element.properties) skip(p.type);
      end();
    }
  }

  // After the last element: the first line that holds more than whitespace, if any.
  bool trailing(int& line_number) {
    std::string_view line;
    while (lines_.next(line, line_number))
      if (!text::only_blanks(line)) return true;
    return false;
  }

 private:
  std::string_view next() {
    const std::string_view token = text::next_token(rest_);
    if (token.empty()) where_.fail("the line ends before the last value the header declares");
    return token;
  }

  text::Lines lines_;
  std::string_view rest_;
  Location where_;
};

// ---------------------------------------------------------------------------------------------

// The properties of the vertex element facet reads, in groups that count only when complete.
struct Layout {
  bool normals = false, uvs = false, colors = false;
  bool byte_colors = false;  // 8-bit sRGB codes (else float, linear)
  Element* vertex = nullptr;
  Element* face = nullptr;
};

class PlyParser {
 public:
  PlyParser(std::string_view bytes, const std::string& path, const Limits& limits,
            Diagnostics& diagnostics)
      : bytes_(bytes), path_(path), limits_(limits), diagnostics_(diagnostics) {}

  MeshFile run() {
    header_ = HeaderParser(bytes_, path_).parse();
    assign_roles();
    check_sizes();
    if (header_.format == Format::kAscii) {
      AsciiReader reader(bytes_, header_, path_);
      // A face of 3 corners takes at least 8 bytes ("3 0 1 2\n"): the corners are reserved for
      // what the file can hold, within the limit, and grow from there for polygons.
      const uint64_t faces = layout_.face ? layout_.face->count : 0;
      allocate(std::min({faces, limits_.max_triangles, uint64_t(bytes_.size()) / 8}));
      read_elements(reader);
      int line = 0;
      if (reader.trailing(line))
        diagnostics_.warn(path_, line, "data after the last element ignored");
    } else {
      const bool big = header_.format == Format::kBinaryBigEndian;
      // First the structure alone (list counts, the triangle total, truncation), so that
      // nothing is allocated for a file that cannot be read whole.
      BinaryReader walker(bytes_, header_.data_offset, big, path_);
      const uint64_t triangles = walk(walker);
      if (walker.remaining() > 0)
        diagnostics_.warn(
            path_, 0, fmt::format("{} bytes after the last element ignored", walker.remaining()));
      allocate(triangles);
      BinaryReader reader(bytes_, header_.data_offset, big, path_);
      read_elements(reader);
    }
    FanScratch scratch;
    for (const FanFace& face : polygons_)
      if (triangulate_fan(face, model_, scratch) == Triangulation::kFanTooLarge)
        warn_at(0, fmt::format("face {}: {} corners and not convex: fan-triangulated (facet "
                               "clips ears of faces up to {} corners)",
                               face.where, face.corners, kMaxEarClippedCorners));
    model_.triangle_material.assign(model_.corners.size() / 3, -1);
    model_.object_count = model_.corners.empty() ? 0 : 1;
    return std::move(model_);
  }

 private:
  void warn_at(int line, const std::string& message) { diagnostics_.warn(path_, line, message); }

  Property* find(Element& element, std::string_view name) {
    for (Property& p : element.properties)
      if (p.name == name) return &p;
    return nullptr;
  }

  // Gives the properties of one group (all present, scalar) their roles; false when the group
  // is absent or partial (its first name then goes to `partial`, for a warning).
  template <size_t N>
  bool group(Element& element, const std::array<std::string_view, N>& names,
             const std::array<Role, N>& roles, std::vector<std::string_view>& partial) {
    std::array<Property*, N> found{};
    size_t present = 0;
    for (size_t i = 0; i < N; ++i) {
      found[i] = find(element, names[i]);
      if (found[i] && found[i]->list)
        throw InputError(
            path_, found[i]->line,
            fmt::format("vertex property '{}' must be a single value, not a list", names[i]));
      if (found[i]) ++present;
    }
    if (present != N) {
      if (present != 0) partial.push_back(names[0]);
      return false;
    }
    for (size_t i = 0; i < N; ++i) found[i]->role = roles[i];
    return true;
  }

  void assign_roles() {
    for (Element& element : header_.elements) {
      if (element.name == "vertex") layout_.vertex = &element;
      if (element.name == "face") layout_.face = &element;
      if (element.name == "tristrips" && element.count > 0)
        warn_at(element.line, "element 'tristrips' (triangle strips) is not supported: ignored");
    }
    if (!layout_.vertex)
      throw InputError(path_, header_.end_line, "the header declares no vertex element");
    Element& vertex = *layout_.vertex;
    std::vector<std::string_view> partial;
    for (std::string_view axis : {"x", "y", "z"}) {
      if (!find(vertex, axis))
        throw InputError(path_, vertex.line,
                         fmt::format("the vertex element has no '{}' property", axis));
    }
    group(vertex, kPositionNames, {Role::kX, Role::kY, Role::kZ}, partial);
    layout_.normals = group(vertex, kNormalNames, {Role::kNx, Role::kNy, Role::kNz}, partial);
    for (const auto& names : kUvNames) {
      if (group(vertex, names, {Role::kU, Role::kV}, partial)) {
        layout_.uvs = true;
        break;
      }
    }
    for (const auto& names : kColorNames) {
      if (group(vertex, names, {Role::kRed, Role::kGreen, Role::kBlue}, partial)) {
        layout_.colors = true;
        break;
      }
    }
    if (layout_.colors) check_color_types(vertex);
    for (std::string_view first : partial) {
      if ((first == "u" || first == "s" || first == "texture_u" || first == "texture_s") &&
          layout_.uvs)
        continue;
      if ((first == "red" || first == "r" || first == "diffuse_red") && layout_.colors) continue;
      warn_at(vertex.line,
              fmt::format("the vertex element has only part of the group that begins with '{}': "
                          "ignored",
                          first));
    }

    if (layout_.face) {
      Element& face = *layout_.face;
      for (Property& p : face.properties) {
        if (p.name != "vertex_indices" && p.name != "vertex_index") continue;
        if (!p.list)
          throw InputError(path_, p.line, fmt::format("face property '{}' must be a list", p.name));
        if (!is_integer(p.type))
          throw InputError(
              path_, p.line,
              fmt::format("'{}' must list whole numbers, not {}", p.name, type_name(p.type)));
        p.role = Role::kIndices;
        break;
      }
      const bool indexed = std::any_of(face.properties.begin(), face.properties.end(),
                                       [](const Property& p) { return p.role == Role::kIndices; });
      if (!indexed && face.count > 0)
        throw InputError(path_, face.line,
                         "the face element has no vertex_indices (or vertex_index) list");
      if (const Property* texcoord = find(face, "texcoord"); texcoord && face.count > 0)
        warn_at(texcoord->line,
                "per-corner UVs (the face texcoord list) are not supported: "
                "ignored");
    }
  }

  // PLY names no colour space. 8-bit colours are what cameras and scanners write: sRGB codes,
  // decoded with the exact transfer function. Float/double colours are taken as already linear
  // 0..1 (as glTF's COLOR_0 is), since a writer that went to the trouble of floats has
  // usually left the 8-bit encoding behind. Any other type is ignored, with a warning.
  void check_color_types(Element& vertex) {
    int bytes = 0, reals = 0;
    for (const Property& p : vertex.properties) {
      if (p.role < Role::kRed || p.role > Role::kBlue) continue;
      if (p.type == PlyType::kUint8) {
        ++bytes;
      } else if (p.type == PlyType::kFloat32 || p.type == PlyType::kFloat64) {
        ++reals;
      } else {
        warn_at(p.line, fmt::format("vertex colour '{}' of type {} is not supported (uchar, float "
                                    "or double): colours ignored",
                                    p.name, type_name(p.type)));
        layout_.colors = false;
      }
    }
    if (layout_.colors && bytes != 0 && reals != 0) {
      warn_at(vertex.line, "vertex colours mix uchar and float channels: colours ignored");
      layout_.colors = false;
    }
    if (!layout_.colors) {
      for (Property& p : vertex.properties)
        if (p.role >= Role::kRed && p.role <= Role::kBlue) p.role = Role::kSkip;
    }
    layout_.byte_colors = bytes == 3;
  }

  // Every record takes some bytes: at least the sum of its scalars' sizes (a list: its count)
  // in binary, and in ASCII at least two per value (a digit and a separator; the file's last
  // value may lack its line end). Counts that the file cannot hold are refused here, before
  // anything is allocated for them, however large they claim to be. (Faces are not assumed to
  // have their 3 corners here, so that a face with fewer is reported as that.)
  void check_sizes() {
    const bool ascii = header_.format == Format::kAscii;
    const uint64_t available = bytes_.size() - header_.data_offset + (ascii ? 1 : 0);
    uint64_t needed = 0;
    for (const Element& element : header_.elements) {
      uint64_t record = 0;
      for (const Property& p : element.properties)
        record += ascii ? 2 : type_size(p.list ? p.count_type : p.type);
      const uint64_t bytes = saturating_multiply(element.count, record);
      needed = saturating_add(needed, bytes);
      if (needed > available)
        throw InputError(
            path_, element.line,
            fmt::format("element '{}' declares {} records of at least {} bytes each, "
                        "more than the {} bytes after the header hold",
                        element.name, element.count, record, bytes_.size() - header_.data_offset));
    }
    // Every face is at least one triangle.
    if (layout_.face && layout_.face->count > limits_.max_triangles)
      throw LimitError(path_, layout_.face->line,
                       fmt::format("{} faces, over the triangle limit of {}", layout_.face->count,
                                   limits_.max_triangles));
    // Corners index positions with an int.
    if (layout_.vertex->count > uint64_t(INT_MAX))
      throw LimitError(
          path_, layout_.vertex->line,
          fmt::format("{} vertices, more than facet indexes ({})", layout_.vertex->count, INT_MAX));
  }

  // The binary structure pass: every list count read and checked, the triangles counted against
  // the limit, nothing stored.
  uint64_t walk(BinaryReader& reader) {
    uint64_t triangles = 0;
    for (const Element& element : header_.elements) {
      if (element.fixed_size()) {
        reader.skip_fixed(element);
        continue;
      }
      for (uint64_t r = 0; r < element.count; ++r) {
        reader.begin(element, r);
        for (const Property& p : element.properties) {
          if (!p.list) {
            reader.skip(p.type);
            continue;
          }
          const uint64_t count = reader.list_count(p);
          if (p.role == Role::kIndices) {
            check_corner_count(reader.where(), count);
            triangles += count - 2;
            if (triangles > limits_.max_triangles) over_limit(reader.where());
          }
          reader.skip_items(p, count);
        }
      }
    }
    return triangles;
  }

  void check_corner_count(const Location& where, uint64_t count) const {
    if (count < 3)
      where.fail(fmt::format("a face needs at least 3 corners, this one has {}", count));
    // Beyond the limit in one face: refused before its corners are read.
    if (count - 2 > limits_.max_triangles)
      where.over_limit(
          fmt::format("a face of {} corners is more than {} triangles, over the "
                      "triangle limit",
                      count, limits_.max_triangles));
  }

  [[noreturn]] void over_limit(const Location& where) const {
    where.over_limit(
        fmt::format("more than {} triangles, over the triangle limit", limits_.max_triangles));
  }

  void allocate(uint64_t triangles) {
    const size_t vertices = size_t(layout_.vertex->count);
    model_.positions.reserve(vertices);
    if (layout_.normals) model_.normals.reserve(vertices);
    if (layout_.uvs) model_.uvs.reserve(vertices);
    if (layout_.colors) model_.colors.reserve(vertices);
    model_.corners.reserve(size_t(triangles) * 3);
  }

  template <class Reader>
  void read_elements(Reader& reader) {
    for (const Element& element : header_.elements) {
      if (element.properties.empty()) continue;  // records of no bytes, in either form
      if (&element == layout_.vertex) {
        read_vertices(reader, element);
      } else if (&element == layout_.face) {
        read_faces(reader, element);
      } else if (element.fixed_size()) {
        reader.skip_fixed(element);
      } else {
        for (uint64_t r = 0; r < element.count; ++r) {
          reader.begin(element, r);
          for (const Property& p : element.properties)
            p.list ? reader.skip_list(p) : reader.skip(p.type);
          reader.end();
        }
      }
    }
  }

  // A coordinate, normal, UV or float colour: finite, and within a float's range.
  static float to_float(const Location& where, const Property& p, double value) {
    if (!std::isfinite(value))
      where.fail(fmt::format("{} is not a finite number ({})", p.name, value));
    if (std::fabs(value) > double(FLT_MAX))
      where.fail(fmt::format("{} = {} is beyond the range of a float (±3.4e38)", p.name, value));
    return float(value);
  }

  template <class Reader>
  void read_vertices(Reader& reader, const Element& element) {
    float value[kVertexValues] = {};
    for (uint64_t r = 0; r < element.count; ++r) {
      reader.begin(element, r);
      for (const Property& p : element.properties) {
        if (p.list) {
          reader.skip_list(p);
        } else if (p.role == Role::kSkip) {
          reader.skip(p.type);
        } else if (p.role >= Role::kRed && layout_.byte_colors) {
          value[int(p.role) - 1] = srgb_code_to_linear(uint8_t(reader.integer(p.type)));
        } else {
          value[int(p.role) - 1] = to_float(reader.where(), p, reader.real(p.type));
        }
      }
      reader.end();
      model_.positions.emplace_back(value[0], value[1], value[2]);
      if (layout_.normals) model_.normals.emplace_back(value[3], value[4], value[5]);
      if (layout_.uvs) model_.uvs.emplace_back(value[6], value[7]);
      if (layout_.colors) {
        const glm::vec3 color(value[8], value[9], value[10]);
        const bool in_range = color.r >= 0.0f && color.r <= 1.0f && color.g >= 0.0f &&
                              color.g <= 1.0f && color.b >= 0.0f && color.b <= 1.0f;
        if (!layout_.byte_colors && !in_range && !warned_color_range_) {
          warned_color_range_ = true;
          warn_at(0, fmt::format("vertex {}: float colour ({}, {}, {}) outside 0..1 (kept as it "
                                 "is; float colours are linear 0..1)",
                                 r, color.r, color.g, color.b));
        }
        model_.colors.push_back(color);
      }
    }
  }

  template <class Reader>
  void read_faces(Reader& reader, const Element& element) {
    const uint64_t vertices = layout_.vertex->count;
    for (uint64_t r = 0; r < element.count; ++r) {
      reader.begin(element, r);
      for (const Property& p : element.properties) {
        if (p.role != Role::kIndices) {
          p.list ? reader.skip_list(p) : reader.skip(p.type);
          continue;
        }
        const uint64_t count = reader.list_count(p);
        check_corner_count(reader.where(), count);
        auto corner = [&] {
          const int64_t index = reader.integer(p.type);
          if (index < 0) reader.where().fail(fmt::format("vertex index {} is negative", index));
          if (uint64_t(index) >= vertices)
            reader.where().fail(
                fmt::format("vertex index {} out of range ({} vertices)", index, vertices));
          MeshCorner c;
          c.position = int(index);
          c.normal = layout_.normals ? c.position : -1;
          c.uv = layout_.uvs ? c.position : -1;
          return c;
        };
        // A fan around the first corner for now, exact for the convex polygons scanners and
        // exporters write; the others are cut once every vertex is read (triangulate_fan).
        if (count > 3) polygons_.push_back({model_.corners.size(), uint32_t(count), int(r)});
        const MeshCorner first = corner();
        MeshCorner previous = corner();
        for (uint64_t k = 2; k < count; ++k) {
          const MeshCorner current = corner();
          if (model_.corners.size() / 3 >= limits_.max_triangles) over_limit(reader.where());
          model_.corners.push_back(first);
          model_.corners.push_back(previous);
          model_.corners.push_back(current);
          previous = current;
        }
      }
      reader.end();
    }
  }

  std::string_view bytes_;
  const std::string& path_;
  const Limits& limits_;
  Diagnostics& diagnostics_;
  Header header_;
  Layout layout_;
  MeshFile model_;
  bool warned_color_range_ = false;
  std::vector<FanFace> polygons_;  // the faces of more than 3 corners
};

}  // namespace

MeshFile parse_ply(std::string_view bytes, const std::string& path, const Limits& limits,
                   Diagnostics& diagnostics) {
  return PlyParser(bytes, path, limits, diagnostics).run();
}

MeshFile load_ply(const std::string& path, const Limits& limits, Diagnostics& diagnostics) {
  const std::vector<uint8_t> bytes = read_file(path, limits);
  return parse_ply(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()),
                   path, limits, diagnostics);
}

}  // namespace facet
