// Error text that quotes bytes from outside (a model server's reply cut at 200 bytes, a file
// name) is made valid UTF-8 where it is made, so that the Status and the episode's error
// record still parse and episodes.jsonl is still written.
#include "common/core/utf8.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "common/eval/result_json.hpp"
#include "common/net/status.hpp"
#include "common/pipeline/scoring.hpp"

namespace travel {
namespace {

const std::string kReplacement = "\xEF\xBF\xBD";

TEST(Utf8, ValidTextIsKeptAsItIs) {
  for (const std::string& text : {std::string(), std::string("plain ASCII"), std::string("caf\xC3\xA9 \xE2\x82\xAC"),
                                 std::string("\xF0\x9F\x9A\xAA door"), std::string("\xF4\x8F\xBF\xBF")}) {
    EXPECT_TRUE(is_valid_utf8(text)) << text;
    EXPECT_EQ(valid_utf8(text), text);
  }
}

TEST(Utf8, EveryBadByteBecomesOneReplacementCharacter) {
  const std::vector<std::pair<std::string, std::string>> cases{
      {"a\xFF" "b", "a" + kReplacement + "b"},                                    // never in UTF-8
      {"\x80", kReplacement},                                                       // a stray continuation
      {"caf\xC3", "caf" + kReplacement},                                           // cut short at the end
      {"\xE2\x82 x", kReplacement + kReplacement + " x"},                         // cut short inside
      {"\xC0\x80", kReplacement + kReplacement},                                  // overlong NUL
      {"\xE0\x80\xAF", kReplacement + kReplacement + kReplacement},               // overlong '/'
      {"\xED\xA0\x80", kReplacement + kReplacement + kReplacement},               // a surrogate
      {"\xF4\x90\x80\x80", kReplacement + kReplacement + kReplacement + kReplacement},  // past U+10FFFF
      {"ok \xC3\xA9\xFE", "ok \xC3\xA9" + kReplacement}};
  for (const auto& [bad, fixed] : cases) {
    EXPECT_FALSE(is_valid_utf8(bad));
    EXPECT_EQ(valid_utf8(bad), fixed);
    EXPECT_TRUE(is_valid_utf8(valid_utf8(bad)));
  }
}

// What a model server's garbage reply did before: the Status did not parse on the other side,
// and the error record made episodes.jsonl's dump() throw.
TEST(Utf8, AnErrorQuotingBadBytesStillTravelsAndIsWritten) {
  const std::string why = "model server http://127.0.0.1:1/v1: reply is not a JSON object: \xFF\xFE garbage \xC3";
  v1::Status parsed;
  ASSERT_TRUE(parsed.ParseFromString(net::make_status(v1::STATUS_CODE_UNAVAILABLE, why).SerializeAsString()));
  EXPECT_EQ(parsed.code(), v1::STATUS_CODE_UNAVAILABLE);
  EXPECT_NE(parsed.message().find("reply is not a JSON object: " + kReplacement + kReplacement + " garbage"),
            std::string::npos);
  Episode episode;
  episode.id = "1_0";
  const EpisodeResult failed = failed_result(episode, why);
  EXPECT_TRUE(is_valid_utf8(failed.error));
  const std::string line = result_to_json(failed).dump();
  EXPECT_EQ(nlohmann::json::parse(line)["error"], failed.error);
}

}  // namespace
}  // namespace travel
