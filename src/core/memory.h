#pragma once
/// The process's peak memory, for stats.json (issue 15, item 3).
#include <sys/resource.h>

namespace penumbra {

/// Peak resident set size of this process so far (MiB): getrusage's ru_maxrss (KiB on Linux). O(1).
inline double peakMemoryMiB() {
  rusage ru{};
  if (getrusage(RUSAGE_SELF, &ru) != 0) return 0;
  return static_cast<double>(ru.ru_maxrss) / 1024.0;
}

}  // namespace penumbra
