// Wavefront OBJ/MTL parser: reads the whole file into memory, pre-scans it for element counts (so
// an over-limit file is rejected before anything large is allocated), then parses it statement by
// statement into MeshFile. Every malformed statement is an InputError naming FILE:LINE.
#include "io/obj_loader.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string_view>
#include <system_error>
#include <unordered_set>

#include "io/image_io.h"
#include "io/polygon_triangulation.h"
#include "io/text_tokens.h"

namespace facet {
namespace {

namespace fs = std::filesystem;
using text::iequals;

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// The wide encoding `text` is in, which facet does not read (OBJ and MTL are ASCII or UTF-8):
// by its byte-order mark, or else by where the NULs fall in its first bytes (ASCII in UTF-16
// has one every other byte, in UTF-32 three of four). Null for anything else.
const char* wide_encoding(std::string_view text) {
  const auto starts = [&](std::string_view bom) { return text.substr(0, bom.size()) == bom; };
  using namespace std::string_view_literals;
  if (starts("\xFF\xFE\0\0"sv)) return "UTF-32 (little-endian)";
  if (starts("\0\0\xFE\xFF"sv)) return "UTF-32 (big-endian)";
  if (starts("\xFF\xFE"sv)) return "UTF-16 (little-endian)";
  if (starts("\xFE\xFF"sv)) return "UTF-16 (big-endian)";
  const size_t n = std::min<size_t>(text.size(), 256) & ~size_t(3);
  if (n < 4) return nullptr;
  size_t zeros[4] = {0, 0, 0, 0};
  for (size_t i = 0; i < n; ++i) zeros[i % 4] += text[i] == '\0';
  const size_t quarter = n / 4;
  if (zeros[0] == 0 && zeros[1] == quarter && zeros[2] == quarter && zeros[3] == quarter)
    return "UTF-32 (little-endian)";
  if (zeros[3] == 0 && zeros[0] == quarter && zeros[1] == quarter && zeros[2] == quarter)
    return "UTF-32 (big-endian)";
  // Most, not all, ASCII-range characters: a few beyond it have no NUL byte in UTF-16.
  const size_t even = zeros[0] + zeros[2], odd = zeros[1] + zeros[3];
  if (odd * 10 >= n / 2 * 9 && even * 10 < n / 2) return "UTF-16 (little-endian)";
  if (even * 10 >= n / 2 * 9 && odd * 10 < n / 2) return "UTF-16 (big-endian)";
  return nullptr;
}

std::string wide_encoding_message(const char* what, const char* encoding) {
  return fmt::format(
      "this {} is {} text; facet reads ASCII or UTF-8 (convert it, e.g. with "
      "iconv -f {} -t UTF-8)",
      what, encoding, std::string_view(encoding).substr(0, 6));
}

// Splits a buffer into logical lines. LF or CRLF ends a line; a backslash right before the line
// end joins the next physical line (OBJ spec "line continuation"); a UTF-8 BOM is skipped. The
// joined copy is only made for continued lines, so ordinary lines cost no allocation.
class LineReader {
 public:
  explicit LineReader(std::string_view text) : p_(text.data()), end_(text.data() + text.size()) {
    if (text.size() >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;
  }

  // The next statement and the number of its first physical line; false at the end of the text.
  bool next(std::string_view& line, int& line_number) {
    if (p_ >= end_) return false;
    line_number = next_line_number_;
    std::string_view piece = physical_line();
    if (piece.empty() || piece.back() != '\\') {
      line = piece;
      return true;
    }
    joined_.assign(piece.data(), piece.size() - 1);
    while (p_ < end_) {
      piece = physical_line();
      joined_ += ' ';
      if (piece.empty() || piece.back() != '\\') {
        joined_.append(piece.data(), piece.size());
        break;
      }
      joined_.append(piece.data(), piece.size() - 1);
    }
    line = joined_;
    return true;
  }

  // Bytes consumed so far, for the pre-scan's early exit.
  const char* position() const { return p_; }

 private:
  // A line ends at LF, CR LF, or a CR alone (classic Mac OS files, which would otherwise be
  // one line of "v 0 0 0\rv 1 0 0\r…").
  std::string_view physical_line() {
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', size_t(end_ - p_)));
    const char* stop = nl ? nl : end_;
    const char* cr = static_cast<const char*>(std::memchr(p_, '\r', size_t(stop - p_)));
    if (cr && cr + 1 != stop) {
      std::string_view piece(p_, size_t(cr - p_));
      p_ = cr + 1;
      ++next_line_number_;
      return piece;
    }
    std::string_view piece(p_, size_t(stop - p_));
    p_ = nl ? nl + 1 : end_;
    ++next_line_number_;
    if (!piece.empty() && piece.back() == '\r') piece.remove_suffix(1);
    return piece;
  }

  const char* p_;
  const char* end_;
  int next_line_number_ = 1;
  std::string joined_;
};

// The next whitespace-separated token of `rest`; empty at the end of the line or where a `#`
// comment begins.
std::string_view next_token(std::string_view& rest) {
  size_t i = 0;
  while (i < rest.size() && is_space(rest[i])) ++i;
  if (i == rest.size() || rest[i] == '#') {
    rest = {};
    return {};
  }
  size_t j = i;
  while (j < rest.size() && !is_space(rest[j])) ++j;
  std::string_view token = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return token;
}

// The rest of the line as one name (file and material names may contain spaces), without the
// surrounding whitespace and without a trailing comment that starts with whitespace + `#`.
std::string_view rest_of_line(std::string_view rest) {
  size_t b = 0;
  while (b < rest.size() && is_space(rest[b])) ++b;
  rest.remove_prefix(b);
  if (!rest.empty() && rest[0] == '#') return {};
  for (size_t i = 1; i < rest.size(); ++i) {
    if (rest[i] == '#' && is_space(rest[i - 1])) {
      rest = rest.substr(0, i);
      break;
    }
  }
  while (!rest.empty() && is_space(rest.back())) rest.remove_suffix(1);
  return rest;
}

// A file name as an OBJ/MTL writes it: `\ ` is an escaped space (tinyobjloader issue 46), any
// other backslash a Windows folder separator.
std::string unescape_file_name(std::string_view name) {
  std::string out;
  out.reserve(name.size());
  for (size_t i = 0; i < name.size(); ++i) {
    if (name[i] != '\\') {
      out += name[i];
    } else if (i + 1 < name.size() && name[i + 1] == ' ') {
      out += ' ';
      ++i;
    } else {
      out += '/';
    }
  }
  return out;
}

// Strict: the whole token must be a finite number. from_chars is locale-independent and exact;
// it rejects the leading '+' that some exporters write, so that is skipped first.
bool try_parse_float(std::string_view token, float& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+' && b + 1 != e && b[1] != '-' && b[1] != '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, value);
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports underflow as out of range too; a tiny value is simply 0 (or denormal).
    double wide = 0.0;
    auto [wptr, wec] = std::from_chars(b, e, wide);
    if (wec != std::errc() || wptr != e || !(std::fabs(wide) < 1.0)) return false;
    value = float(wide);
    return true;
  }
  return ec == std::errc() && ptr == e && std::isfinite(value);
}

float parse_float(std::string_view token, const std::string& file, int line) {
  float value = 0.0f;
  if (token.empty()) throw InputError(file, line, "a number is missing");
  if (!try_parse_float(token, value)) {
    // A finite number beyond a float's range (1e308) is not "not a number": say which it is.
    double wide = 0.0;
    const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), wide);
    if (error == std::errc() && end == token.data() + token.size() && std::isfinite(wide))
      throw InputError(file, line,
                       fmt::format("'{}' is beyond the range of a float (±3.4e38)", token));
    throw InputError(file, line, fmt::format("'{}' is not a finite number", token));
  }
  return value;
}

// Warnings a file can repeat thousands of times (one per face corner, per unknown line) are
// reported once per kind, with the first line and the count; --strict still fails on the first.
class RepeatedWarnings {
 public:
  RepeatedWarnings(std::string file, Diagnostics& diagnostics)
      : file_(std::move(file)), diagnostics_(diagnostics) {}

  template <class MakeMessage>
  void add(std::string_view key, int line, MakeMessage make_message) {
    auto it = index_.find(key);
    if (it != index_.end()) {
      ++entries_[it->second].count;
      return;
    }
    std::string message = make_message();
    if (diagnostics_.strict()) diagnostics_.warn(file_, line, message);  // throws
    index_.emplace(std::string(key), entries_.size());
    entries_.push_back({std::move(message), line, 1});
  }

  void flush() {
    for (const Entry& entry : entries_) {
      diagnostics_.warn(file_, entry.line,
                        entry.count > 1
                            ? fmt::format("{} ({} times in this file)", entry.message, entry.count)
                            : entry.message);
    }
    entries_.clear();
    index_.clear();
  }

 private:
  struct Entry {
    std::string message;
    int line;
    long long count;
  };
  std::string file_;
  Diagnostics& diagnostics_;
  std::vector<Entry> entries_;
  std::map<std::string, size_t, std::less<>> index_;
};

// ---------------------------------------------------------------------------------------------
// MTL

// Known MTL statements facet has no use for: accepted silently, since every exporter writes some.
bool is_ignored_mtl_statement(std::string_view key) {
  static constexpr std::string_view kIgnored[] = {"Ka",        "Ni",     "illum",  "Tf",     "Kt",
                                                  "sharpness", "map_Ka", "map_Ns", "map_Tr", "disp",
                                                  "decal",     "refl",   "map_aat"};
  for (std::string_view k : kIgnored) {
    if (iequals(key, k)) return true;
  }
  return false;
}

// Texture-map options (MTL spec, "Options for texture map statements") and how many arguments
// each takes; -o/-s/-t take 1 to 3 numbers.
struct TextureOption {
  std::string_view name;
  int min_args, max_args;
};
constexpr TextureOption kTextureOptions[] = {
    {"-blendu", 1, 1}, {"-blendv", 1, 1},  {"-bm", 1, 1},   {"-boost", 1, 1},     {"-cc", 1, 1},
    {"-clamp", 1, 1},  {"-imfchan", 1, 1}, {"-mm", 2, 2},   {"-o", 1, 3},         {"-s", 1, 3},
    {"-t", 1, 3},      {"-texres", 1, 1},  {"-type", 1, 1}, {"-colorspace", 1, 1}};

const TextureOption* find_texture_option(std::string_view token) {
  for (const TextureOption& option : kTextureOptions) {
    if (token == option.name) return &option;
  }
  return nullptr;
}

bool is_numeric_option(std::string_view name) {
  return name == "-bm" || name == "-boost" || name == "-mm" || name == "-o" || name == "-s" ||
         name == "-t" || name == "-texres";
}

class MtlParser {
 public:
  MtlParser(const std::string& path, Diagnostics& diagnostics, std::vector<ObjMaterial>& materials,
            MaterialNames& names, uint64_t max_materials)
      : max_materials_(max_materials),
        path_(path),
        folder_(fs::path(path).parent_path()),
        diagnostics_(diagnostics),
        repeated_(path, diagnostics),
        materials_(materials),
        names_(names) {}

  void parse(std::string_view text) {
    // The name table sized once (for up to 4M names, 32 MB of buckets) from a count of the
    // keyword, so that a library of millions of materials is not rehashed a table at a time.
    size_t newmtls = 0;
    for (size_t at = text.find("newmtl"); at != std::string_view::npos && newmtls < (1u << 22);
         at = text.find("newmtl", at + 6))
      ++newmtls;
    names_.reserve(names_.size() + newmtls);
    LineReader reader(text);
    std::string_view line;
    while (reader.next(line, line_)) statement(line);
    repeated_.flush();
  }

 private:
  void statement(std::string_view rest) {
    const std::string_view key = next_token(rest);
    if (key.empty()) return;
    if (iequals(key, "newmtl")) {
      const std::string_view name = rest_of_line(rest);
      if (name.empty()) throw InputError(path_, line_, "newmtl without a name");
      d_given_ = false;
      // One warning however many names come again (with their count), not one each. A name
      // defined again is read (its errors are errors) into a scratch material, not kept: no
      // triangle can use it, and millions of repeats cost no memory.
      if (!names_.emplace(std::string(name), materials_.size()).second) {
        repeated_.add("defined again", line_, [&] {
          return fmt::format("material '{}' defined again; the first one is used", name);
        });
        current_ = kRepeated;
        repeated_material_ = ObjMaterial{};
        return;
      }
      if (materials_.size() >= max_materials_)
        throw LimitError(
            path_, line_,
            fmt::format("more than {} materials, over the material limit", max_materials_));
      current_ = materials_.size();
      materials_.emplace_back();
      materials_.back().name = std::string(name);
      return;
    }
    if (is_ignored_mtl_statement(key)) return;
    const bool known = iequals(key, "Kd") || iequals(key, "Ks") || iequals(key, "Ke") ||
                       iequals(key, "Ns") || iequals(key, "d") || iequals(key, "Tr") ||
                       iequals(key, "map_Kd") || iequals(key, "map_Ks") || iequals(key, "map_Ke") ||
                       iequals(key, "map_d") || is_bump(key);
    if (!known) {
      repeated_.add(fmt::format("unknown {}", key), line_,
                    [&] { return fmt::format("unknown MTL statement '{}' ignored", key); });
      return;
    }
    if (current_ == kNoMaterial) {
      repeated_.add("before newmtl", line_,
                    [&] { return fmt::format("'{}' before any newmtl ignored", key); });
      return;
    }
    ObjMaterial& m = current_ == kRepeated ? repeated_material_ : materials_[current_];
    if (iequals(key, "Kd")) {
      color(rest, m.kd);
    } else if (iequals(key, "Ks")) {
      color(rest, m.ks);
    } else if (iequals(key, "Ke")) {
      color(rest, m.ke);
    } else if (iequals(key, "Ns")) {
      m.ns = single_number(rest, key);
    } else if (iequals(key, "d")) {
      std::string_view token = next_token(rest);
      if (token == "-halo") token = next_token(rest);  // a view-dependent dissolve: use d itself
      m.d = parse_float(token, path_, line_);
      expect_end(rest, key);
      d_given_ = true;
    } else if (iequals(key, "Tr")) {
      const float tr = single_number(rest, key);
      if (!d_given_) m.d = 1.0f - tr;  // an explicit d wins over its complement
    } else if (iequals(key, "map_Kd")) {
      texture(rest, m.map_kd, nullptr);
    } else if (iequals(key, "map_Ks")) {
      texture(rest, m.map_ks, nullptr);
    } else if (iequals(key, "map_Ke")) {
      texture(rest, m.map_ke, nullptr);
    } else if (iequals(key, "map_d")) {
      texture(rest, m.map_d, nullptr);
    } else {
      texture(rest, m.map_bump, &m.bump_multiplier);
    }
  }

  static bool is_bump(std::string_view key) {
    return iequals(key, "map_Bump") || iequals(key, "bump") || iequals(key, "norm") ||
           iequals(key, "map_norm");
  }

  void expect_end(std::string_view rest, std::string_view key) {
    const std::string_view extra = next_token(rest);
    if (!extra.empty()) {
      throw InputError(path_, line_, fmt::format("unexpected '{}' after {}", extra, key));
    }
  }

  float single_number(std::string_view rest, std::string_view key) {
    const std::string_view token = next_token(rest);
    if (token.empty()) throw InputError(path_, line_, fmt::format("{} needs a number", key));
    const float value = parse_float(token, path_, line_);
    expect_end(rest, key);
    return value;
  }

  // "r g b", or "r" alone meaning grey (MTL spec); spectral and CIE XYZ forms are not supported.
  void color(std::string_view rest, glm::vec3& out) {
    std::string_view probe = rest;
    const std::string_view first = next_token(probe);
    if (first == "spectral" || first == "xyz") {
      diagnostics_.warn(path_, line_,
                        fmt::format("'{}' colours are not supported; ignored", first));
      return;
    }
    float v[3];
    int n = 0;
    for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
      if (n == 3) throw InputError(path_, line_, "a colour takes 1 or 3 numbers");
      v[n++] = parse_float(token, path_, line_);
    }
    if (n == 1) {
      out = glm::vec3(v[0]);
    } else if (n == 3) {
      out = glm::vec3(v[0], v[1], v[2]);
    } else {
      throw InputError(path_, line_, "a colour takes 1 or 3 numbers");
    }
  }

  // Parses the options at the front of `rest` (advancing it past them). With `apply` false it only
  // checks: true when the options are well-formed up to where a non-option token begins.
  bool options(std::string_view& rest, bool apply, float* bump_multiplier) {
    for (;;) {
      std::string_view probe = rest;
      const std::string_view token = next_token(probe);
      if (token.size() < 2 || token[0] != '-') return true;
      const TextureOption* option = find_texture_option(token);
      if (!option) {
        if (apply) {
          repeated_.add(fmt::format("option {}", token), line_,
                        [&] { return fmt::format("unknown texture option '{}' ignored", token); });
        }
        rest = probe;
        continue;
      }
      const bool numeric = is_numeric_option(option->name);
      int n = 0;
      float first = 0.0f;
      for (; n < option->max_args; ++n) {
        std::string_view after = probe;
        const std::string_view arg = next_token(after);
        float value = 0.0f;
        if (arg.empty()) break;
        if (numeric && !try_parse_float(arg, value)) break;
        if (n == 0) first = value;
        probe = after;
      }
      if (n < option->min_args) {
        if (!apply) return false;
        throw InputError(
            path_, line_,
            fmt::format("texture option {} needs {} argument(s)", token, option->min_args));
      }
      if (apply && option->name == "-bm" && bump_multiplier) *bump_multiplier = first;
      rest = probe;
    }
  }

  void texture(std::string_view rest, std::string& out, float* bump_multiplier) {
    options(rest, true, bump_multiplier);
    std::string_view name = rest_of_line(rest);
    // Options may also follow the file name ("map_bump bumpmap2.jpg -bm 1.5",
    // texture-options-issue-85): a tail that parses entirely as options is taken off the name.
    for (size_t i = 1; i + 1 < name.size(); ++i) {
      if (name[i] != '-' || !is_space(name[i - 1])) continue;
      std::string_view tail = name.substr(i);
      std::string_view tail_name = tail.substr(0, tail.find_first_of(" \t"));
      if (!find_texture_option(tail_name)) continue;
      std::string_view check = tail;
      if (options(check, false, nullptr) && next_token(check).empty()) {
        options(tail, true, bump_multiplier);
        name = rest_of_line(name.substr(0, i));
        break;
      }
    }
    if (name.empty()) {
      diagnostics_.warn(path_, line_, "texture statement without a file name ignored");
      return;
    }
    out = path_beside(folder_.string(), unescape_file_name(name));
  }

  uint64_t max_materials_;
  const std::string& path_;
  fs::path folder_;
  Diagnostics& diagnostics_;
  RepeatedWarnings repeated_;
  std::vector<ObjMaterial>& materials_;  // shared by all the OBJ's libraries
  MaterialNames& names_;                 // and the first of each name among them
  static constexpr size_t kNoMaterial = ~size_t(0);
  static constexpr size_t kRepeated = kNoMaterial - 1;  // filling repeated_material_
  size_t current_ = kNoMaterial;                        // this library's newmtl being filled
  ObjMaterial repeated_material_;
  int line_ = 0;
  bool d_given_ = false;
};

// ---------------------------------------------------------------------------------------------
// OBJ

enum class Keyword { kNone, kV, kVt, kVn, kF, kUsemtl, kOther };

Keyword classify(std::string_view key) {
  if (key.empty()) return Keyword::kNone;
  if (key.size() == 1) {
    if (key[0] == 'v') return Keyword::kV;
    if (key[0] == 'f') return Keyword::kF;
  } else if (key.size() == 2 && key[0] == 'v') {
    if (key[1] == 't') return Keyword::kVt;
    if (key[1] == 'n') return Keyword::kVn;
  } else if (key == "usemtl") {
    return Keyword::kUsemtl;
  }
  return Keyword::kOther;
}

// Element counts of the whole file, found before parsing so that an over-limit file is rejected
// before the big arrays exist, the arrays are allocated once, and positive indices may refer to
// vertices defined later in the file (as tinyobjloader allows).
struct Counts {
  uint64_t positions = 0, uvs = 0, normals = 0, triangles = 0;
  uint64_t usemtls = 0;  // statements, so at least the distinct names among them
};

// is_space as one table load, for the pre-scan below (a plain array: even std::array's
// operator[] is a call in a Debug build).
struct BlankTable {
  bool is_blank[256];
};
constexpr BlankTable kBlank = [] {
  BlankTable table{};
  for (char c : {' ', '\t', '\r', '\v', '\f'}) table.is_blank[static_cast<unsigned char>(c)] = true;
  return table;
}();

// Raw pointer loops rather than LineReader and next_token: this reads every byte of a file that
// may be 2 GiB, and must refuse an over-limit one in well under a second even in a Debug or
// sanitizer build, where each small helper would be a real call. Its rules for statements,
// continuation lines, tokens and comments are exactly theirs, so its counts are the parse's.
Counts prescan(std::string_view text, const std::string& path, const Limits& limits) {
  Counts counts;
  const char* p = text.data();
  const char* const end = p + text.size();
  if (text.size() >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
  int line_number = 1;
  while (p < end) {
    const int statement_line = line_number;
    Keyword kind = Keyword::kNone;
    uint64_t tokens = 0;  // the keyword included
    bool comment = false;
    bool continued = true;
    while (continued && p < end) {
      const char* newline = static_cast<const char*>(std::memchr(p, '\n', size_t(end - p)));
      const char* stop = newline ? newline : end;
      const char* next = newline ? newline + 1 : end;
      // A CR alone ends a line too (LineReader::physical_line).
      const char* cr = static_cast<const char*>(std::memchr(p, '\r', size_t(stop - p)));
      if (cr && cr + 1 != stop) stop = cr, next = cr + 1;
      ++line_number;
      if (stop > p && stop[-1] == '\r') --stop;
      continued = stop > p && stop[-1] == '\\';
      if (continued) --stop;  // LineReader replaces it by a space: a token ends here
      // Only the keyword matters, and for `f` the number of tokens after it.
      if (!comment && (kind == Keyword::kNone || kind == Keyword::kF)) {
        bool in_token = false;
        for (const char* q = p; q < stop; ++q) {
          if (kBlank.is_blank[static_cast<unsigned char>(*q)]) {
            in_token = false;
          } else if (!in_token) {
            if (*q == '#') {
              comment = true;
              break;
            }
            in_token = true;
            if (++tokens == 1) {
              const char* key_end = q;
              while (key_end < stop && !kBlank.is_blank[static_cast<unsigned char>(*key_end)])
                ++key_end;
              kind = (*q == 'f' && key_end == q + 1)
                         ? Keyword::kF  // the hot case, without a call
                         : classify(std::string_view(q, size_t(key_end - q)));
              if (kind != Keyword::kF) break;
              q = key_end - 1;
            }
          }
        }
      }
      p = next;
    }
    switch (kind) {
      case Keyword::kV:
        ++counts.positions;
        break;
      case Keyword::kVt:
        ++counts.uvs;
        break;
      case Keyword::kVn:
        ++counts.normals;
        break;
      case Keyword::kUsemtl:
        ++counts.usemtls;
        break;
      case Keyword::kF:
        if (tokens >= 4) counts.triangles += tokens - 3;  // corners - 2
        if (counts.triangles > limits.max_triangles) {
          throw LimitError(
              path, statement_line,
              fmt::format("more than {} triangles, over the triangle limit", limits.max_triangles));
        }
        break;
      default:
        break;
    }
  }
  return counts;
}

bool parse_index(const char* b, const char* e, long long& value) {
  if (b != e && *b == '+') ++b;
  auto [ptr, ec] = std::from_chars(b, e, value);
  return ec == std::errc() && ptr == e;
}

class ObjParser {
 public:
  ObjParser(const std::string& path, const Limits& limits, Diagnostics& diagnostics)
      : path_(path),
        folder_(fs::path(path).parent_path()),
        limits_(limits),
        diagnostics_(diagnostics),
        repeated_(path, diagnostics) {}

  MeshFile run(std::string_view text) {
    if (const char* encoding = wide_encoding(text))
      throw InputError(path_, 0, wide_encoding_message("OBJ", encoding));
    counts_ = prescan(text, path_, limits_);
    model_.positions.reserve(counts_.positions);
    model_.uvs.reserve(counts_.uvs);
    model_.normals.reserve(counts_.normals);
    model_.corners.reserve(counts_.triangles * 3);
    model_.triangle_material.reserve(counts_.triangles);
    // Sized once for up to 4M names (32 MB of buckets): a file with a name per face would
    // otherwise rehash them all a table at a time; past that, growth is still amortized.
    used_slots_.reserve(std::min<uint64_t>(counts_.usemtls, 1 << 22));

    LineReader reader(text);
    std::string_view line;
    while (reader.next(line, line_)) statement(line);

    // The pre-scan's counts validated the indices; they must be the parse's own.
    if (model_.positions.size() != counts_.positions || model_.uvs.size() != counts_.uvs ||
        model_.normals.size() != counts_.normals ||
        model_.corners.size() != counts_.triangles * 3) {
      throw std::logic_error(path_ + ": OBJ pre-scan and parse disagree (a facet bug)");
    }
    triangulate_polygons();
    resolve_materials();
    repeated_.flush();
    if (model_.object_count == 0 && !model_.corners.empty()) model_.object_count = 1;
    return std::move(model_);
  }

 private:
  void statement(std::string_view rest) {
    const std::string_view key = next_token(rest);
    switch (classify(key)) {
      case Keyword::kNone:
        return;
      case Keyword::kV: {
        float v[7];
        const int n = numbers(rest, v, 7);
        // x y z, x y z w (w is for rational curves, meaningless for a mesh), or x y z r g b
        // (the vertex-colour extension that MeshLab and ZBrush write); colours are not used.
        if (n != 3 && n != 4 && n != 6) {
          throw InputError(path_, line_, fmt::format("v takes 3, 4 or 6 numbers, not {}", n));
        }
        model_.positions.emplace_back(v[0], v[1], v[2]);
        return;
      }
      case Keyword::kVt: {
        float v[3];
        const int n = numbers(rest, v, 3);
        if (n < 1) throw InputError(path_, line_, "vt takes 1 to 3 numbers");
        model_.uvs.emplace_back(v[0], n > 1 ? v[1] : 0.0f);
        return;
      }
      case Keyword::kVn: {
        float v[3];
        if (numbers(rest, v, 3) != 3) throw InputError(path_, line_, "vn takes 3 numbers");
        model_.normals.emplace_back(v[0], v[1], v[2]);
        return;
      }
      case Keyword::kF:
        face(rest);
        return;
      case Keyword::kUsemtl:
      case Keyword::kOther:
        break;
    }
    if (key == "o") {
      ++model_.object_count;
    } else if (key == "g") {
      ++model_.group_count;
    } else if (key == "s") {
      // Smoothing groups: facet uses the file's normals or computes its own (SPEC §3).
    } else if (key == "usemtl") {
      use_material(rest_of_line(rest));
    } else if (key == "mtllib") {
      material_library(rest_of_line(rest));
    } else if (key == "l" || key == "p") {
      repeated_.add(key, line_, [&] {
        return fmt::format("'{}' elements ignored ({})", key, key == "l" ? "lines" : "points");
      });
    } else {
      repeated_.add(fmt::format("unknown {}", key), line_,
                    [&] { return fmt::format("unknown OBJ statement '{}' ignored", key); });
    }
  }

  // Parses up to `max` numbers; more than `max` is an error. Returns how many there were.
  int numbers(std::string_view rest, float* out, int max) {
    int n = 0;
    for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
      if (n == max) throw InputError(path_, line_, fmt::format("more than {} numbers", max));
      out[n++] = parse_float(token, path_, line_);
    }
    return n;
  }

  void face(std::string_view rest) {
    face_.clear();
    for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
      face_.push_back(corner(token));
    }
    if (face_.size() < 3) {
      throw InputError(
          path_, line_,
          fmt::format("a face needs at least 3 corners, this one has {}", face_.size()));
    }
    // A fan around the first corner for now: exact for the convex polygons exporters write.
    // A face may name vertices defined after it, so polygons are looked at once all positions
    // are known (triangulate_polygons).
    if (face_.size() > 3)
      polygons_.push_back({model_.corners.size(), uint32_t(face_.size()), line_});
    for (size_t i = 1; i + 1 < face_.size(); ++i) {
      model_.corners.push_back(face_[0]);
      model_.corners.push_back(face_[i]);
      model_.corners.push_back(face_[i + 1]);
      model_.triangle_material.push_back(current_material_);
    }
  }

  // One corner: v, v/vt, v//vn or v/vt/vn.
  MeshCorner corner(std::string_view token) {
    const char* p = token.data();
    const char* end = p + token.size();
    const char* slash1 = static_cast<const char*>(std::memchr(p, '/', token.size()));
    const char* slash2 =
        slash1 ? static_cast<const char*>(std::memchr(slash1 + 1, '/', size_t(end - slash1 - 1)))
               : nullptr;
    const char* position_end = slash1 ? slash1 : end;
    long long raw = 0;
    if (!parse_index(p, position_end, raw) ||
        (slash2 && std::memchr(slash2 + 1, '/', size_t(end - slash2 - 1)))) {
      throw InputError(path_, line_, fmt::format("malformed face corner '{}'", token));
    }
    MeshCorner c;
    c.position = resolve(raw, model_.positions.size(), counts_.positions);
    if (c.position < 0) {
      if (raw == 0) throw InputError(path_, line_, "vertex index 0 is invalid (OBJ counts from 1)");
      throw InputError(path_, line_,
                       fmt::format("vertex index {} out of range ({} vertices)", raw,
                                   raw < 0 ? model_.positions.size() : counts_.positions));
    }
    if (!slash1) return c;
    const char* uv_end = slash2 ? slash2 : end;
    if (uv_end != slash1 + 1) {
      if (!parse_index(slash1 + 1, uv_end, raw)) {
        throw InputError(path_, line_, fmt::format("malformed face corner '{}'", token));
      }
      c.uv = resolve(raw, model_.uvs.size(), counts_.uvs);
      if (c.uv < 0) {
        repeated_.add("uv index", line_, [&] {
          return fmt::format("uv index {} out of range ({} uvs); dropped", raw,
                             raw < 0 ? model_.uvs.size() : counts_.uvs);
        });
      }
    } else if (!slash2) {
      throw InputError(path_, line_, fmt::format("malformed face corner '{}'", token));  // "1/"
    }
    if (!slash2) return c;
    if (slash2 + 1 == end || !parse_index(slash2 + 1, end, raw)) {
      throw InputError(path_, line_, fmt::format("malformed face corner '{}'", token));
    }
    c.normal = resolve(raw, model_.normals.size(), counts_.normals);
    if (c.normal < 0) {
      repeated_.add("normal index", line_, [&] {
        return fmt::format("normal index {} out of range ({} normals); dropped", raw,
                           raw < 0 ? model_.normals.size() : counts_.normals);
      });
    }
    return c;
  }

  // 1-based, or negative = relative to the elements defined so far (OBJ spec); -1 when invalid.
  static int resolve(long long raw, uint64_t defined_so_far, uint64_t total) {
    if (raw > 0) return uint64_t(raw) <= total ? int(raw - 1) : -1;
    // 0 - uint64_t(raw) is |raw| for every negative raw, LLONG_MIN included (whose negation as
    // a long long would overflow: fuzz/regressions/obj/).
    if (raw < 0 && 0 - uint64_t(raw) <= defined_so_far) return int(int64_t(defined_so_far) + raw);
    return -1;
  }

  // usemtl may come before the mtllib that defines its material, so names are resolved at the end.
  void use_material(std::string_view name) {
    if (name.empty()) {
      diagnostics_.warn(path_, line_, "usemtl without a name: default material used");
      current_material_ = -1;
      return;
    }
    const auto [slot, added] = used_slots_.emplace(std::string(name), int(used_names_.size()));
    current_material_ = slot->second;
    if (added) used_names_.push_back({std::string(name), line_});
  }

  void resolve_materials() {
    std::vector<int> slot_to_material(used_names_.size(), -1);
    for (size_t i = 0; i < used_names_.size(); ++i) {
      if (const auto m = material_names_.find(used_names_[i].name); m != material_names_.end())
        slot_to_material[i] = int(m->second);  // the first definition of a name
      else
        diagnostics_.warn(
            path_, used_names_[i].line,
            fmt::format("unknown material '{}': default material used", used_names_[i].name));
    }
    for (int& m : model_.triangle_material) {
      if (m >= 0) m = slot_to_material[size_t(m)];
    }
  }

  // "mtllib a.mtl b.mtl" lists several libraries, and names may contain spaces, written plainly
  // or escaped as `\ `. A plain name with spaces is the whole rest of the line when that file
  // exists; otherwise the line is split at unescaped whitespace and each library loaded.
  void material_library(std::string_view rest) {
    if (rest.empty()) {
      diagnostics_.warn(path_, line_, "mtllib without a file name ignored");
      return;
    }
    const std::string whole = path_beside(folder_.string(), unescape_file_name(rest));
    // Outside the sandbox is an error before anything is asked of the file system, so that
    // the answer never tells whether a file out there exists.
    check_sandbox(whole, limits_);
    std::error_code ec;
    if (fs::is_regular_file(whole, ec)) {
      load_material_library(whole);
      return;
    }
    std::vector<std::string> paths;
    std::string current;
    auto end_name = [&] {
      if (!current.empty())
        paths.push_back(path_beside(folder_.string(), unescape_file_name(current)));
      current.clear();
    };
    for (size_t i = 0; i < rest.size(); ++i) {
      if (rest[i] == '\\' && i + 1 < rest.size() && rest[i + 1] == ' ') {
        current += "\\ ";  // kept escaped until unescape_file_name
        ++i;
      } else if (is_space(rest[i])) {
        end_name();
      } else {
        current += rest[i];
      }
    }
    end_name();
    for (const std::string& path : paths) check_sandbox(path, limits_);
    size_t found = 0;
    for (const std::string& path : paths) found += fs::is_regular_file(path, ec) ? 1 : 0;
    if (found == 0) paths.assign(1, whole);  // report the line as one name, not its pieces
    for (const std::string& path : paths) {
      if (!fs::is_regular_file(path, ec)) {
        repeated_.add("no library " + path, line_, [&] {
          return fmt::format("material library '{}' {}; default material used", path,
                             why_not_a_library(path));
        });
      } else {
        load_material_library(path);
      }
    }
  }

  // Why `path` cannot be read as an MTL: what the file system says it is.
  static std::string why_not_a_library(const std::string& path) {
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec.value() == ELOOP) return "is a loop of symbolic links";
    if (ec || !fs::exists(status)) return "not found";
    if (fs::is_directory(status)) return "is a folder";
    return "is not a regular file (a device, FIFO or socket)";
  }

  // Each library once, however many mtllib lines name it: its materials are there already. One
  // that cannot be read (an I/O error: /proc/self/mem) is a warning, like a missing one (SPEC
  // §2); one over a limit is an error, like every limit.
  void load_material_library(const std::string& mtl_path) {
    if (!loaded_libraries_.insert(mtl_path).second) return;
    model_.material_libraries.push_back(mtl_path);
    std::string text;
    try {
      text = read_text_file(mtl_path, limits_);
    } catch (const LimitError&) {
      throw;
    } catch (const InputError& error) {
      diagnostics_.warn("", 0, std::string(error.what()) + "; default material used");
      return;
    }
    if (const char* encoding = wide_encoding(text)) {
      diagnostics_.warn(mtl_path, 0, wide_encoding_message("MTL", encoding) + "; not read");
      return;
    }
    parse_mtl(text, mtl_path, diagnostics_, model_.materials, material_names_,
              limits_.max_materials);
  }

  // Each polygon's fan (face()) replaced by its triangulation where that differs.
  void triangulate_polygons() {
    FanScratch scratch;
    for (const FanFace& face : polygons_)
      if (triangulate_fan(face, model_, scratch) == Triangulation::kFanTooLarge)
        diagnostics_.warn(path_, face.where,
                          fmt::format("a face of {} corners is not convex: fan-triangulated "
                                      "(facet clips ears of faces up to {} corners)",
                                      face.corners, kMaxEarClippedCorners));
  }

  struct UsedName {
    std::string name;
    int line;
  };

  const std::string& path_;
  fs::path folder_;
  const Limits& limits_;
  Diagnostics& diagnostics_;
  RepeatedWarnings repeated_;
  Counts counts_;
  MeshFile model_;
  std::vector<MeshCorner> face_;                     // reused: no allocation per face
  std::vector<FanFace> polygons_;                    // the faces of more than 3 corners
  std::vector<UsedName> used_names_;                 // in order of first use: a slot each
  std::unordered_map<std::string, int> used_slots_;  // the slot of each used name
  MaterialNames material_names_;                     // of model_.materials
  std::unordered_set<std::string> loaded_libraries_;
  int current_material_ = -1;  // index into used_names_ until resolve_materials()
  int line_ = 0;
};

}  // namespace

void parse_mtl(std::string_view text, const std::string& path, Diagnostics& diagnostics,
               std::vector<ObjMaterial>& materials, MaterialNames& names, uint64_t max_materials) {
  MtlParser(path, diagnostics, materials, names, max_materials).parse(text);
}

MeshFile parse_obj(std::string_view text, const std::string& path, const Limits& limits,
                   Diagnostics& diagnostics) {
  return ObjParser(path, limits, diagnostics).run(text);
}

MeshFile load_obj(const std::string& path, const Limits& limits, Diagnostics& diagnostics) {
  return parse_obj(read_text_file(path, limits), path, limits, diagnostics);
}

}  // namespace facet
