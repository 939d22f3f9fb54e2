#pragma once
/// Messages on stderr: warnings, and a progress line for long runs (rewritten in place on a terminal).
#include <mutex>
#include <string>

namespace penumbra {

void logWarning(const std::string& message);
void logInfo(const std::string& message);

/// A progress line on stderr, "label: done/total (pct%)"; updates at most every 0.2 s; quiet when
/// stderr is not a terminal unless `always` (then one line at the end). Thread-safe update().
class Progress {
 public:
  Progress(std::string label, long total);
  ~Progress();
  void update(long done);
  void finish();

 private:
  std::string m_label;
  long m_total;
  double m_lastPrint = -1;
  bool m_tty;
  bool m_finished = false;
  std::mutex m_mutex;
  double m_start;
};

}  // namespace penumbra
