// The line and token scanning the PLY and STL text forms share (and the OBJ/MTL parser's
// case-insensitive keywords): LF or CRLF lines with their
// numbers, whitespace-separated tokens, and strict locale-independent numbers (from_chars).
#pragma once

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <system_error>

namespace facet::text {

// ASCII case-insensitive equality (keywords: MTL's Kd/kd, STL's SOLID/solid), whatever the locale.
inline bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    char x = a[i], y = b[i];
    if (x >= 'A' && x <= 'Z') x = char(x - 'A' + 'a');
    if (y >= 'A' && y <= 'Z') y = char(y - 'A' + 'a');
    if (x != y) return false;
  }
  return true;
}

inline bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f';
}

// Physical lines of `text` from `begin`, numbered from `first_line`; the line end (LF or CRLF)
// is not part of a line, and a last line without one is still a line.
class Lines {
 public:
  Lines(std::string_view text, size_t begin, int first_line)
      : p_(text.data() + begin), end_(text.data() + text.size()), next_number_(first_line) {}

  bool next(std::string_view& line, int& number) {
    if (p_ >= end_) return false;
    const char* nl = static_cast<const char*>(std::memchr(p_, '\n', size_t(end_ - p_)));
    const char* stop = nl ? nl : end_;
    line = std::string_view(p_, size_t(stop - p_));
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    p_ = nl ? nl + 1 : end_;
    number = next_number_++;
    return true;
  }

  // Where the next line begins, and its number.
  const char* position() const { return p_; }
  int next_number() const { return next_number_; }

 private:
  const char* p_;
  const char* end_;
  int next_number_;
};

// The next whitespace-separated token of `rest` (advancing past it); empty at the end.
inline std::string_view next_token(std::string_view& rest) {
  size_t i = 0;
  while (i < rest.size() && is_blank(rest[i])) ++i;
  size_t j = i;
  while (j < rest.size() && !is_blank(rest[j])) ++j;
  const std::string_view token = rest.substr(i, j - i);
  rest.remove_prefix(j);
  return token;
}

inline bool only_blanks(std::string_view text) {
  for (char c : text)
    if (!is_blank(c) && c != '\n') return false;
  return true;
}

// True for a decimal number whose magnitude is below 1 (its first significant digit lies after
// the point, the exponent counted in): how an out-of-range result is known to be an underflow.
inline bool below_one(const char* b, const char* e) {
  if (b != e && (*b == '-' || *b == '+')) ++b;
  int64_t lead = 0;  // the decimal exponent of the first significant digit, before the 'e'
  int64_t integer_digits = 0;
  bool point = false, significant = false;
  const char* p = b;
  for (; p != e && *p != 'e' && *p != 'E'; ++p) {
    if (*p == '.') {
      point = true;
    } else if (!point) {
      if (significant || *p != '0') {
        significant = true;
        ++integer_digits;
      }
    } else if (!significant) {
      --lead;
      if (*p != '0') significant = true;
    }
  }
  if (integer_digits > 0) lead = integer_digits - 1;
  int64_t exponent = 0;
  if (p != e) {
    ++p;
    if (p != e && *p == '+') ++p;
    const auto [end, ec] = std::from_chars(p, e, exponent);
    // An exponent beyond int64 decides by its sign alone.
    if (ec == std::errc::result_out_of_range) return *p == '-';
    if (ec != std::errc() || end != e) return false;
  }
  if (exponent < 0 && lead < INT64_MIN - exponent) return true;
  if (exponent > 0 && lead > INT64_MAX - exponent) return false;
  return lead + exponent < 0;
}

// The whole token as a number (from_chars: exact, locale-independent; "nan" and "inf" parse,
// the caller decides whether they may). A leading '+', which some exporters write and
// from_chars refuses, is accepted. A value too small for a double is 0 (or denormal), not an
// error; one too large is.
inline bool parse_real(std::string_view token, double& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+' && b + 1 != e && b[1] != '-' && b[1] != '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, e, value);
  if (ptr != e) return false;
  if (ec == std::errc::result_out_of_range) {
    if (!below_one(b, e)) return false;
    value = (*b == '-') ? -0.0 : 0.0;
    return true;
  }
  return ec == std::errc();
}

// The whole token as a whole number (a leading '+' accepted).
inline bool parse_integer(std::string_view token, int64_t& value) {
  const char* b = token.data();
  const char* e = b + token.size();
  if (b != e && *b == '+' && b + 1 != e && b[1] != '-' && b[1] != '+') ++b;
  const auto [ptr, ec] = std::from_chars(b, e, value);
  return ec == std::errc() && ptr == e;
}

}  // namespace facet::text
