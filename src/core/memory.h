#pragma once
/// The process's memory: its peak for stats.json, its current resident size and the `--memory-limit`
/// budget the solver checks while it refines (issue 15, item 3).
#include <sys/resource.h>

#include <cstdint>
#include <optional>
#include <string>

namespace penumbra {

/// Peak resident set size of this process so far (MiB): getrusage's ru_maxrss (KiB on Linux). O(1).
inline double peakMemoryMiB() {
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

/// Current resident set size of this process (bytes): /proc/self/statm's second field × the page size
/// (one small read, a few microseconds; 0 when it cannot be read).
uint64_t residentBytes();

/// A size on the command line: digits with an optional fraction and an optional binary suffix K, M, G or
/// T (KiB, MiB, GiB, TiB; case-insensitive, an optional trailing "B" or "iB"; no suffix: bytes), e.g.
/// "4G", "500M", "1.5g", "65536". nullopt for anything else, zero, or more than 2^60 bytes.
std::optional<uint64_t> parseByteSize(const std::string& text);

/// The process-wide memory limit (bytes; 0: none), set by `--memory-limit`; solvers whose own
/// SolverOptions::memoryLimitBytes is 0 use it.
void setMemoryLimitBytes(uint64_t bytes);
uint64_t memoryLimitBytes();

/// A cheap check of the resident size against a limit, for the places that create elements and links:
/// exceeded() reads the resident size once every `every` calls (and keeps answering true once it has
/// passed). Not thread-safe: call it from serial code.
class MemoryBudget {
 public:
  explicit MemoryBudget(uint64_t limitBytes, int every = 1024) : m_limit(limitBytes), m_every(every) {}
  bool enabled() const { return m_limit > 0; }
  uint64_t limit() const { return m_limit; }
  /// True once the resident size has been seen above the limit.
  bool exceeded() {
    if (m_limit == 0 || m_exceeded) return m_exceeded;
    if (++m_calls < m_every) return false;
    m_calls = 0;
    return check();
  }
  /// Reads the resident size now.
  bool check() {
    if (m_limit == 0 || m_exceeded) return m_exceeded;
    const uint64_t rss = residentBytes();
    if (rss > m_limit) {
      m_exceeded = true;
      m_residentAtStop = rss;
    }
    return m_exceeded;
  }
  bool hasExceeded() const { return m_exceeded; }
  uint64_t residentAtStop() const { return m_residentAtStop; }

 private:
  uint64_t m_limit;
  int m_every;
  int m_calls = 0;
  bool m_exceeded = false;
  uint64_t m_residentAtStop = 0;
};

}  // namespace penumbra
