#pragma once
/// Failure mechanisms (docs/numerics.md, STYLE §5):
///  - contract violations abort with a message (PENUMBRA_CHECK);
///  - bad input throws InputError carrying file:line, caught once in cli/ (exit code 2);
///  - an output that cannot be written throws OutputError carrying its path, caught once in cli/ (exit
///    code 3): a full disk or a read-only folder is not bad input;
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

/// An output file (or folder) that cannot be written. `path` is the file as the caller named it; what()
/// is the one line the CLI prints: "path: message". Writers leave no partial file under `path`
/// (core/atomic_file.h).
class OutputError : public std::runtime_error {
 public:
  OutputError(std::string path, const std::string& message);
  const std::string& path() const { return m_path; }
  const std::string& message() const { return m_message; }

 private:
  std::string m_path;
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
