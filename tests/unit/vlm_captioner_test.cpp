#include "common/backends/vlm_captioner.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"

namespace travel {
namespace {

std::shared_ptr<const model::ModelEndpoint> endpoint() {
  model::ServerOptions server;
  server.base_url = "http://127.0.0.1:9/v1";
  server.model = "none";
  return std::make_shared<const model::ModelEndpoint>("vlm-captioning", server, nullptr, "captioning");
}

VlmCaptioner captioner(int crops_per_request) {
  model::PanoramaImageOptions images;
  images.image_root = "/nonexistent";
  CaptionOptions options;
  options.crops_per_request = crops_per_request;
  return VlmCaptioner(endpoint(), images, options);
}

TEST(VlmCaptioner, RequestsCoverTheTwentyFourViewsRowByRow) {
  const auto by_row = captioner(8);
  EXPECT_EQ(by_row.requests_per_viewpoint(), 3);
  const auto second = by_row.views_of_request(1);
  ASSERT_EQ(second.size(), 8u);
  for (int s = 0; s < 8; ++s) {
    EXPECT_EQ(second[static_cast<size_t>(s)].row, 1);
    EXPECT_EQ(second[static_cast<size_t>(s)].sector, s);
  }
  EXPECT_EQ(second[0].describe(), "heading 0 - 45, looking level");
  EXPECT_DOUBLE_EQ(second[2].direction().heading_deg, 112.5);
  EXPECT_DOUBLE_EQ(by_row.views_of_request(0)[0].direction().elevation_deg, -30);
  EXPECT_EQ(captioner(24).requests_per_viewpoint(), 1);
  EXPECT_EQ(captioner(1).requests_per_viewpoint(), 24);
  EXPECT_EQ(captioner(1).views_of_request(23)[0].describe(), "heading 315 - 360, looking up");
}

TEST(VlmCaptioner, CropsPerRequestMustDivideTwentyFour) {
  EXPECT_THROW(captioner(5), Error);
  EXPECT_THROW(captioner(0), Error);
}

TEST(VlmCaptioner, MultiCropReplyIsAnArrayOfOneCaptionPerImage) {
  const auto two = VlmCaptioner::parse_reply("[\"a kitchen with a sink\", \"a  hallway\\nwith a door \"]", 2);
  ASSERT_TRUE(two);
  EXPECT_EQ((*two)[0], "a kitchen with a sink");
  EXPECT_EQ((*two)[1], "a hallway with a door");
  EXPECT_TRUE(VlmCaptioner::parse_reply("```json\n[\"a\", \"b\"]\n```", 2));
  EXPECT_FALSE(VlmCaptioner::parse_reply("[\"a\"]", 2));            // too few
  EXPECT_FALSE(VlmCaptioner::parse_reply("[\"a\", 3]", 2));         // not a string
  EXPECT_FALSE(VlmCaptioner::parse_reply("[\"a\", \"  \"]", 2));    // empty caption
  EXPECT_FALSE(VlmCaptioner::parse_reply("a kitchen; a hallway", 2));
}

TEST(VlmCaptioner, OneCropReplyIsItsFirstNonEmptyLine) {
  const auto one = VlmCaptioner::parse_reply("\n  a bedroom with a large bed  \nThe walls are white.", 1);
  ASSERT_TRUE(one);
  EXPECT_EQ((*one)[0], "a bedroom with a large bed");
  EXPECT_FALSE(VlmCaptioner::parse_reply(" \n\t ", 1));
}

TEST(VlmCaptioner, PromptCarriesEveryImageAndNamesEachView) {
  const auto c = captioner(8);
  const auto conversation = VlmCaptioner::prompt(c.views_of_request(2), std::vector<std::string>(8, "jpeg"));
  ASSERT_EQ(conversation.size(), 2u);
  const auto& parts = conversation[1].content;
  ASSERT_EQ(parts.size(), 9u);
  EXPECT_NE(parts.back().data.find("8. heading 315 - 360, looking up"), std::string::npos);
  EXPECT_NE(parts.back().data.find("JSON array of 8 strings"), std::string::npos);
}

}  // namespace
}  // namespace travel
