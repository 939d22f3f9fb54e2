// core/memory.h: the --memory-limit size syntax, the resident size and the budget's check.
#include "core/memory.h"

#include <gtest/gtest.h>

#include <vector>

using namespace penumbra;

TEST(ParseByteSize, AcceptsBytesAndBinarySuffixes) {
  EXPECT_EQ(parseByteSize("65536"), 65536u);
  EXPECT_EQ(parseByteSize("500M"), 500ull << 20);
  EXPECT_EQ(parseByteSize("4G"), 4ull << 30);
  EXPECT_EQ(parseByteSize("4g"), 4ull << 30);
  EXPECT_EQ(parseByteSize("4GB"), 4ull << 30);
  EXPECT_EQ(parseByteSize("4GiB"), 4ull << 30);
  EXPECT_EQ(parseByteSize("1.5K"), 1536u);
  EXPECT_EQ(parseByteSize("2T"), 2ull << 40);
  EXPECT_EQ(parseByteSize("100B"), 100u);
}

TEST(ParseByteSize, RefusesAnythingElse) {
  for (const char* bad : {"", "0", "0M", "-1", "-1G", "abc", "4X", "4 G", " 4G", "4G ", "1e9", ".5G", "5.G", "4GG",
                          "4Gx", "4iB", "nan", "inf", "2000000000T"})
    EXPECT_FALSE(parseByteSize(bad).has_value()) << bad;
}

TEST(MemoryBudget, ResidentSizeIsPlausibleAndTheBudgetTrips) {
  const uint64_t rss = residentBytes();
  EXPECT_GT(rss, 1u << 20);  // a GoogleTest process holds more than 1 MiB
  EXPECT_LE(static_cast<double>(rss) / (1 << 20), peakMemoryMiB() + 1);
  MemoryBudget none(0);
  EXPECT_FALSE(none.enabled());
  for (int i = 0; i < 5000; ++i) EXPECT_FALSE(none.exceeded());
  // A limit far above: never exceeded.
  MemoryBudget high(uint64_t(1) << 50, 4);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(high.exceeded());
  // One byte: the check every 4 calls trips on the 4th and stays tripped.
  MemoryBudget low(1, 4);
  EXPECT_FALSE(low.exceeded());
  EXPECT_FALSE(low.exceeded());
  EXPECT_FALSE(low.exceeded());
  EXPECT_TRUE(low.exceeded());
  EXPECT_TRUE(low.hasExceeded());
  EXPECT_TRUE(low.exceeded());
  EXPECT_GT(low.residentAtStop(), 1u);
}

TEST(MemoryBudget, SeesMemoryThatIsTouched) {
  const uint64_t before = residentBytes();
  std::vector<char> block(32u << 20, 1);  // 32 MiB, written
  MemoryBudget budget(before + (8u << 20), 1);
  EXPECT_TRUE(budget.exceeded()) << "resident " << residentBytes() << " before " << before;
  EXPECT_EQ(block[12345], 1);
}

TEST(MemoryLimit, ProcessWideSetting) {
  EXPECT_EQ(memoryLimitBytes(), 0u);
  setMemoryLimitBytes(123);
  EXPECT_EQ(memoryLimitBytes(), 123u);
  setMemoryLimitBytes(0);
}
