#pragma once
/// Messages on stderr: warnings, information, and the progress of long phases (issue 15, item 5).
#include <atomic>
#include <mutex>
#include <string>

namespace penumbra {

void logWarning(const std::string& message);
/// Information lines ("penumbra: ..."); none in quiet mode.
void logInfo(const std::string& message);

/// How progress is shown (process-wide; the command line's --quiet sets kNone):
/// kAuto: a live bar rewritten in place when stderr is a terminal, plain lines when it is not (a log
/// file, CI); kPlain: plain lines whatever stderr is; kNone: nothing, and no logInfo lines either.
enum class ProgressMode : uint8_t { kAuto, kPlain, kNone };
void setProgressMode(ProgressMode mode);
ProgressMode progressMode();

/// The progress of one phase on stderr, only ever on stderr (outputs never depend on it).
/// On a terminal: a bar, "label [#####.....] 45% 123/456 3.1 s", rewritten at most every 0.1 s and
/// erased when the phase ends (then, with `summary`, a line "penumbra: label: 456 in 3.1 s").
/// Not on a terminal: a line "penumbra: label: 45% (123/456), 10.0 s" every 10 s of a long phase, and
/// at the end "penumbra: label: 456 in 12.3 s" when the phase printed any line or with `summary`.
/// total ≤ 0: the amount is unknown (done is shown without a percentage). update() and advance() are
/// thread-safe and cheap (a clock read; the print is skipped when another thread is printing).
class Progress {
 public:
  Progress(std::string label, long total, bool summary = false);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;
  /// `done` units of the total are complete.
  void update(long done);
  /// n more units are complete.
  void advance(long n = 1);
  void finish();

 private:
  void show(long done, bool force);
  std::string m_label;
  long m_total;
  bool m_summary;
  bool m_enabled;
  bool m_tty;
  std::atomic<long> m_done{0};
  double m_start;
  double m_lastPrint;
  bool m_printed = false;
  bool m_finished = false;
  std::mutex m_mutex;
};

}  // namespace penumbra
