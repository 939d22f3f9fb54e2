#include "core/log.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <mutex>

namespace penumbra {

namespace {

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

std::atomic<ProgressMode> g_mode{ProgressMode::kAuto};
/// A bar is on the terminal's last line: messages erase it first (the next update redraws it).
std::atomic<bool> g_barShown{false};
std::mutex g_stderrMutex;

void eraseBar() {
  if (g_barShown.exchange(false)) std::fputs("\r\033[K", stderr);
}

constexpr double kBarInterval = 0.1;    // s between redraws of a bar
constexpr double kPlainInterval = 10.0; // s between plain lines

}  // namespace

void setProgressMode(ProgressMode mode) { g_mode.store(mode); }
ProgressMode progressMode() { return g_mode.load(); }

void logWarning(const std::string& message) {
  std::lock_guard<std::mutex> lock(g_stderrMutex);
  eraseBar();
  std::fprintf(stderr, "penumbra: warning: %s\n", message.c_str());
}

void logInfo(const std::string& message) {
  if (progressMode() == ProgressMode::kNone) return;
  std::lock_guard<std::mutex> lock(g_stderrMutex);
  eraseBar();
  std::fprintf(stderr, "penumbra: %s\n", message.c_str());
}

Progress::Progress(std::string label, long total, bool summary)
    : m_label(std::move(label)), m_total(total), m_summary(summary),
      m_enabled(progressMode() != ProgressMode::kNone),
      m_tty(progressMode() == ProgressMode::kAuto && isatty(STDERR_FILENO) != 0), m_start(nowSeconds()),
      m_lastPrint(m_start) {}

Progress::~Progress() { finish(); }

void Progress::update(long done) {
  m_done.store(done, std::memory_order_relaxed);
  show(done, false);
}

void Progress::advance(long n) { show(m_done.fetch_add(n, std::memory_order_relaxed) + n, false); }

void Progress::show(long done, bool force) {
  if (!m_enabled || m_finished) return;
  const double t = nowSeconds();
  if (!force && t - m_lastPrint < (m_tty ? kBarInterval : kPlainInterval)) return;
  std::unique_lock<std::mutex> lock(m_mutex, std::try_to_lock);
  if (!lock.owns_lock()) return;
  if (!force && t - m_lastPrint < (m_tty ? kBarInterval : kPlainInterval)) return;
  m_lastPrint = t;
  const double elapsed = t - m_start;
  const double fraction = m_total > 0 ? std::clamp(static_cast<double>(done) / static_cast<double>(m_total), 0.0, 1.0) : 0.0;
  std::lock_guard<std::mutex> out(g_stderrMutex);
  if (m_tty) {
    constexpr int kWidth = 30;
    if (m_total > 0) {
      const int filled = static_cast<int>(fraction * kWidth);
      std::fprintf(stderr, "\r\033[K%s [%s%s] %3.0f%% %ld/%ld %.1f s", m_label.c_str(), std::string(filled, '#').c_str(),
                   std::string(kWidth - filled, '.').c_str(), 100 * fraction, done, m_total, elapsed);
    } else {
      std::fprintf(stderr, "\r\033[K%s: %ld %.1f s", m_label.c_str(), done, elapsed);
    }
    g_barShown = true;
  } else {
    if (m_total > 0)
      std::fprintf(stderr, "penumbra: %s: %.0f%% (%ld/%ld), %.1f s\n", m_label.c_str(), 100 * fraction, done, m_total, elapsed);
    else
      std::fprintf(stderr, "penumbra: %s: %ld, %.1f s\n", m_label.c_str(), done, elapsed);
    m_printed = true;
  }
  std::fflush(stderr);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(m_mutex);
  if (m_finished) return;
  m_finished = true;
  if (!m_enabled) return;
  std::lock_guard<std::mutex> out(g_stderrMutex);
  eraseBar();
  if (m_summary || m_printed) {
    const long done = m_done.load() > 0 || m_total <= 0 ? m_done.load() : m_total;
    std::fprintf(stderr, "penumbra: %s: %ld in %.2f s\n", m_label.c_str(), done, nowSeconds() - m_start);
    std::fflush(stderr);
  }
}

}  // namespace penumbra
