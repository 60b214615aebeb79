#include "core/diagnostics.h"

namespace facet {

namespace {

// Messages quote what a file holds (a token, a key, a path), and a hostile file controls that:
// control bytes (a newline would break SPEC §2's one line; escape sequences would reach the
// terminal) become '?', and a quote megabytes long is cut, so a message stays one short line.
constexpr size_t kMaxMessageBytes = 1024;

std::string one_short_line(const std::string& text) {
  std::string out = text.size() > kMaxMessageBytes ? text.substr(0, kMaxMessageBytes) : text;
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F) c = '?';
  if (text.size() > kMaxMessageBytes)
    out += "... (" + std::to_string(text.size() - kMaxMessageBytes) + " more bytes)";
  return out;
}

}  // namespace

std::string locate(const std::string& file, int line, const std::string& message) {
  if (file.empty()) return one_short_line(message);
  if (line > 0) return one_short_line(file + ":" + std::to_string(line) + ": " + message);
  return one_short_line(file + ": " + message);
}

InputError::InputError(const std::string& message) : std::runtime_error(locate("", 0, message)) {}

InputError::InputError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(locate(file, line, message)), file_(file), line_(line) {}

void Diagnostics::warn(const std::string& file, int line, const std::string& message) {
  if (strict_) throw InputError(file, line, message);
  if (warnings_.size() < kMaxKept) {
    warnings_.push_back(locate(file, line, message));
    return;
  }
  ++not_kept_;
  const std::string count = std::to_string(not_kept_) + " more warning" +
                            (not_kept_ == 1 ? "" : "s") + " not shown (the first " +
                            std::to_string(kMaxKept) + " are)";
  if (not_kept_ == 1)
    warnings_.push_back(locate(file, 0, count));
  else
    warnings_.back() = locate(file, 0, count);
}

}  // namespace facet
