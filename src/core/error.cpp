#include "core/error.h"

#include <cstdio>
#include <cstdlib>

namespace penumbra {

static std::string formatInputError(const std::string& file, int line, const std::string& message) {
  if (line > 0) return file + ":" + std::to_string(line) + ": " + message;
  return file + ": " + message;
}

InputError::InputError(std::string file, int line, const std::string& message)
    : std::runtime_error(formatInputError(file, line, message)),
      m_file(std::move(file)),
      m_line(line),
      m_message(message) {}

OutputError::OutputError(std::string path, const std::string& message)
    : std::runtime_error(path + ": " + message), m_path(std::move(path)), m_message(message) {}

void checkFailed(const char* expr, const char* file, int line, const std::string& message) {
  std::fprintf(stderr, "penumbra: internal error: CHECK(%s) failed at %s:%d: %s\n", expr, file, line,
               message.c_str());
  std::abort();
}

}  // namespace penumbra
