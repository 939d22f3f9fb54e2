// core/log.h: progress lines when stderr is not a terminal, and nothing in quiet mode.
#include "core/log.h"

#include <gtest/gtest.h>

#include <thread>
#include <vector>

using namespace penumbra;

TEST(Progress, PlainModeEndsWithASummaryLine) {
  setProgressMode(ProgressMode::kPlain);
  ::testing::internal::CaptureStderr();
  {
    Progress p("linking", 1000, true);
    std::vector<std::thread> workers;
    for (int t = 0; t < 4; ++t)
      workers.emplace_back([&] {
        for (int i = 0; i < 250; ++i) p.advance();
      });
    for (std::thread& w : workers) w.join();
  }
  { Progress silent("short phase", 10); silent.update(10); }  // a short phase without summary: no line
  const std::string err = ::testing::internal::GetCapturedStderr();
  setProgressMode(ProgressMode::kAuto);
  EXPECT_NE(err.find("penumbra: linking: 1000 in "), std::string::npos) << err;
  EXPECT_EQ(err.find("short phase"), std::string::npos) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos) << "no bar when not on a terminal: " << err;
}

TEST(Progress, QuietModePrintsNothing) {
  setProgressMode(ProgressMode::kNone);
  ::testing::internal::CaptureStderr();
  {
    Progress p("linking", 10, true);
    p.update(10);
  }
  logInfo("iteration 1");
  logWarning("still shown");
  const std::string err = ::testing::internal::GetCapturedStderr();
  setProgressMode(ProgressMode::kAuto);
  EXPECT_EQ(err, "penumbra: warning: still shown\n");
}
