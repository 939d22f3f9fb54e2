#pragma once
/// Wall-clock timing for the per-phase figures in stats.json, and the process's CPU time.
#include <chrono>
#include <ctime>

namespace penumbra {

class Timer {
 public:
  Timer() : m_start(std::chrono::steady_clock::now()) {}
  /// Seconds since construction or the last reset().
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  }
  void reset() { m_start = std::chrono::steady_clock::now(); }

 private:
  std::chrono::steady_clock::time_point m_start;
};

/// CPU seconds (user + system) of the whole process, every thread, since it started
/// (CLOCK_PROCESS_CPUTIME_ID). The difference over a phase in which only that phase runs is its CPU time,
/// which, unlike wall time, does not grow with other processes' load on a shared machine.
inline double processCpuSeconds() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0;
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

}  // namespace penumbra
