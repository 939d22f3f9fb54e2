#pragma once
/// Failure mechanisms (docs/numerics.md, STYLE §5):
///  - contract violations abort with a message (PENUMBRA_CHECK);
///  - bad input throws InputError carrying file:line, caught once in cli/ (exit code 2);
///  - geometric degeneracy is a normal result (std::optional / enums), never an error.
#include <stdexcept>
#include <string>

namespace penumbra {

/// Bad user input. `file` is the path as given by the user; `line` is 1-based, 0 when the problem is not
/// tied to a line (a missing file, say). what() is the one line the CLI prints: "file:line: message".
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, int line, const std::string& message);
  const std::string& file() const { return m_file; }
  int line() const { return m_line; }
  const std::string& message() const { return m_message; }

 private:
  std::string m_file;
  int m_line;
  std::string m_message;
};

[[noreturn]] void checkFailed(const char* expr, const char* file, int line, const std::string& message);

}  // namespace penumbra

/// Aborts with a message when `cond` is false: for internal invariants, never for user input.
#define PENUMBRA_CHECK(cond, msg)                                                  \
  do {                                                                             \
    if (!(cond)) ::penumbra::checkFailed(#cond, __FILE__, __LINE__, (msg));         \
  } while (0)

#ifdef NDEBUG
#define PENUMBRA_DCHECK(cond, msg) \
  do {                             \
  } while (0)
#else
#define PENUMBRA_DCHECK(cond, msg) PENUMBRA_CHECK(cond, msg)
#endif
