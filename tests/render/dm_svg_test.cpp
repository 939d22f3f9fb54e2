// The discontinuity mesh's SVG drawing of one receiver (render draws; dm exposes its faces and edges).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "core/error.h"
#include "render/dm_svg.h"
#include "support/built_dm.h"

using namespace penumbra;

namespace {

TEST(DmSvg, DrawsAReceiverAndThrowsWhenItCannotWrite) {
  const auto b = shipped("occluder");
  const std::string svg = std::string(PENUMBRA_BINARY_DIR) + "/dm_test_occluder_floor.svg";
  const DmLight& l = b->dm->lights()[0];
  const int floorIndex = l.receiverOf[2];
  ASSERT_GE(floorIndex, 0);
  writeDmSvg(svg, *b->dm, 0, floorIndex);
  FILE* f = std::fopen(svg.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  char head[64] = {};
  const size_t n = std::fread(head, 1, sizeof head - 1, f);
  std::fclose(f);
  EXPECT_GT(n, 0u);
  EXPECT_NE(std::string(head).find("<?xml"), std::string::npos);
  EXPECT_THROW(writeDmSvg("/nonexistent-dir/x.svg", *b->dm, 0, floorIndex), OutputError);
}

}  // namespace
