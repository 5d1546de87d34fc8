#include "common/backends/call_estimate.hpp"

#include <gtest/gtest.h>

namespace travel {
namespace {

TEST(CallEstimate, ImageTokensAreTheLargerAccounting) {
  EXPECT_EQ(image_tokens(1024, 512), 37 * 19);  // patches above 2 tiles (425)
  EXPECT_EQ(image_tokens(512, 512), 19 * 19);
  EXPECT_EQ(image_tokens(100, 50), 255);        // one tile above 4 x 2 patches
}

}  // namespace
}  // namespace travel
