#include "core/diagnostics.h"

namespace facet {

std::string locate(const std::string& file, int line, const std::string& message) {
  if (file.empty()) return message;
  if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
  return file + ": " + message;
}

InputError::InputError(const std::string& file, int line, const std::string& message)
    : std::runtime_error(locate(file, line, message)) {}

void Diagnostics::warn(const std::string& file, int line, const std::string& message) {
  if (strict_) throw InputError(file, line, message);
  warnings_.push_back(locate(file, line, message));
}

}  // namespace facet
