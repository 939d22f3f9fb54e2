#include "core/log.h"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <mutex>

namespace penumbra {

static double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void logWarning(const std::string& message) { std::fprintf(stderr, "penumbra: warning: %s\n", message.c_str()); }
void logInfo(const std::string& message) { std::fprintf(stderr, "penumbra: %s\n", message.c_str()); }

Progress::Progress(std::string label, long total)
    : m_label(std::move(label)), m_total(total), m_tty(isatty(STDERR_FILENO) != 0),
      m_start(nowSeconds()) {}

Progress::~Progress() {
  finish();
}

void Progress::update(long done) {
  if (!m_tty) return;
  std::lock_guard<std::mutex> lock(m_mutex);
  double t = nowSeconds();
  if (t - m_lastPrint < 0.2) return;
  m_lastPrint = t;
  double pct = m_total > 0 ? 100.0 * static_cast<double>(done) / static_cast<double>(m_total) : 0.0;
  std::fprintf(stderr, "\r%s: %ld/%ld (%.0f%%) %.1f s   ", m_label.c_str(), done, m_total, pct, t - m_start);
  std::fflush(stderr);
}

void Progress::finish() {
  if (m_finished) return;
  m_finished = true;
  if (m_tty && m_lastPrint >= 0) std::fprintf(stderr, "\r%s: done in %.1f s          \n", m_label.c_str(),
                                              nowSeconds() - m_start);
}

}  // namespace penumbra
