#include "core/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/error.h"

namespace penumbra {
namespace {

std::string errnoText() { return std::strerror(errno); }

/// Creates a fresh, empty temporary file beside `path` and returns its name.
std::string createTemporaryBeside(const std::string& path) {
  static std::atomic<unsigned long> counter{0};
  namespace fs = std::filesystem;
  const fs::path target(path);
  // Hidden name "<dir>/.<file>.tmp-<pid>-<n>" (appended piecewise: GCC 12 warns falsely on "." + string)
  std::string stem(".");
  stem += target.filename().string();
  stem += ".tmp-";
  stem += std::to_string(getpid());
  stem += "-";
  for (int attempt = 0; attempt < 100; ++attempt) {
    const fs::path tmp = target.parent_path() / (stem + std::to_string(counter.fetch_add(1)));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) {
      ::close(fd);
      return tmp.string();
    }
    if (errno != EEXIST) throw OutputError(path, "cannot write: " + errnoText());
  }
  throw OutputError(path, "cannot write: no free temporary file name");
}

}  // namespace

void writeFileAtomically(const std::string& path, const std::function<void(const std::string& tmp)>& write) {
  const std::string tmp = createTemporaryBeside(path);
  try {
    write(tmp);
  } catch (const OutputError& e) {
    std::remove(tmp.c_str());
    throw OutputError(path, e.message());  // named by the target, not the temporary
  } catch (const std::exception& e) {
    std::remove(tmp.c_str());
    throw OutputError(path, std::string("cannot write: ") + e.what());
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string reason = errnoText();
    std::remove(tmp.c_str());
    throw OutputError(path, "cannot write: " + reason);
  }
}

void writeFileAtomically(const std::string& path, std::string_view bytes) {
  writeFileAtomically(path, [&](const std::string& tmp) {
    std::FILE* f = std::fopen(tmp.c_str(), "wb");
    if (!f) throw OutputError(tmp, "cannot write: " + errnoText());
    const size_t written = std::fwrite(bytes.data(), 1, bytes.size(), f);
    const bool flushed = std::fflush(f) == 0;
    const std::string reason = errnoText();
    const bool closed = std::fclose(f) == 0;
    if (written != bytes.size() || !flushed || !closed) throw OutputError(tmp, "cannot write: " + reason);
  });
}

}  // namespace penumbra
