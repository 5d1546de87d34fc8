// REVERIE's pointer reads captions through the candidates' views and boxes, never their names
// (unless it is the oracle), and the target comes from the instruction's landmarks.
#include "common/backends/object_pointer.hpp"

#include <gtest/gtest.h>

#include "common/method/object_target.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/tiny_text_scene.hpp"

namespace travel {
namespace {

TEST(ObjectPointer, ABoxLiesInTheSectorOfItsCentresHeading) {
  const std::array<int, 4> centred{280, 200, 80, 80}, left_edge{0, 0, 0, 480}, right_edge{640, 0, 0, 480};
  EXPECT_EQ(ObjectPointer::sector_of(12, centred), 0);   // heading 0
  EXPECT_EQ(ObjectPointer::sector_of(13, centred), 0);   // 30
  EXPECT_EQ(ObjectPointer::sector_of(14, centred), 1);   // 60
  EXPECT_EQ(ObjectPointer::sector_of(35, centred), 7);   // 330, looking up
  EXPECT_EQ(ObjectPointer::sector_of(0, left_edge), 7);  // 0 - 37.6 degrees
  EXPECT_EQ(ObjectPointer::sector_of(1, right_edge), 1); // 30 + 37.6
}

class Pointing : public ::testing::Test {
 protected:
  void SetUp() override {
    testing::write_tiny_word_vectors(dir_.path() / "vectors.bin");
    NavGraph graph("tiny", {"p", "q"}, {{0, 0, 0}, {1, 0, 0}}, {{0, 1}});
    ObservationStore observations;
    auto& p = observations.at("p");
    p.has_captions = true;
    p.captions[0].middle = "a kitchen with a stove";
    p.captions[1].middle = "a bedroom with a bed";
    // Named to mislead: a pointer that read names would choose by them.
    p.objects.push_back({5, "bed", {12}, {{280, 200, 80, 80}}});    // in sector 0's level caption
    p.objects.push_back({6, "stove", {14}, {{280, 200, 80, 80}}});  // in sector 1's
    p.objects.push_back({7, "stove", {}, {}});                      // within 3 m, hidden
    observations.at("q").has_captions = true;
    scene_ = std::make_unique<Scene>(std::move(graph), nullptr, std::move(observations));
  }
  int pointed(const std::string& target, bool oracle = false) const {
    EmbeddedTextOptions options;
    options.word_vectors = dir_.path() / "vectors.bin";
    options.use_objects = oracle;
    const ObjectPointer pointer(std::make_shared<const PhraseMatcher>(options));
    const auto answer = pointer.point(*scene_, target, {"p", "q"});
    EXPECT_EQ(answer.size(), 1u);  // q sees no object
    return answer.empty() ? -1 : answer[0].object;
  }

  testing::TempDir dir_;
  std::unique_ptr<Scene> scene_;
};

TEST_F(Pointing, TheCaptionOfTheViewACandidateLiesInChoosesItNotItsName) {
  EXPECT_EQ(pointed("stove"), 5);
  EXPECT_EQ(pointed("bed"), 6);
}

TEST_F(Pointing, TheOracleReadsTheNames) {
  EXPECT_EQ(pointed("stove", true), 6);
  EXPECT_EQ(pointed("bed", true), 5);
}

TEST_F(Pointing, ALargerBoxWinsAmongEquals) {
  auto& p = const_cast<NodeObservation&>(*scene_->observations().find("p"));
  p.objects.push_back({8, "thing", {12}, {{0, 0, 640, 480}}});
  EXPECT_EQ(pointed("stove"), 8);
}

TEST_F(Pointing, AnObjectsEvidenceIsGatheredFromEveryNodeThatSeesIt) {
  // From q, the same objects 5 and 6 are seen large and the other way round: 5 in the bed's
  // caption, 6 in the stove's. Over both nodes, 6 is the stove, also at p.
  auto& q = const_cast<NodeObservation&>(*scene_->observations().find("q"));
  q.captions[0].middle = "a kitchen with a stove";
  q.captions[1].middle = "a bedroom with a bed";
  q.objects.push_back({5, "bed", {14}, {{200, 120, 240, 240}}});    // sector 1: the bed's caption
  q.objects.push_back({6, "stove", {12}, {{200, 120, 240, 240}}});  // sector 0: the stove's
  EmbeddedTextOptions options;
  options.word_vectors = dir_.path() / "vectors.bin";
  options.use_objects = false;
  const ObjectPointer pointer(std::make_shared<const PhraseMatcher>(options));
  const auto alone = pointer.point(*scene_, "stove", {"p"});  // p's own captions
  ASSERT_EQ(alone.size(), 1u);
  EXPECT_EQ(alone[0].object, 5);
  const auto both = pointer.point(*scene_, "stove", {"p", "q"});
  ASSERT_EQ(both.size(), 2u);
  EXPECT_EQ(both[0].node, "p");
  EXPECT_EQ(both[0].object, 6);
  EXPECT_EQ(both[1].object, 6);
  // The same evidence wherever it is seen from; the size tie-break is the node's own box.
  EXPECT_NEAR(both[1].score - both[0].score, ObjectPointer::kSizeWeight * (240.0 * 240 - 80.0 * 80) / (640 * 480), 1e-12);
  EXPECT_EQ(pointer.point(*scene_, "bed", {"p", "q"})[0].object, 5);
}

TEST_F(Pointing, TheAnchorsCaptionsTellTwoEqualCandidatesApart) {
  // Both captions name the stove; only sector 1's the shelf it is placed by.
  auto& p = const_cast<NodeObservation&>(*scene_->observations().find("p"));
  p.captions[0].middle = "a stove";
  p.captions[1].middle = "a stove on a shelf";
  EmbeddedTextOptions options;
  options.word_vectors = dir_.path() / "vectors.bin";
  options.use_objects = false;
  const auto matcher = std::make_shared<const PhraseMatcher>(options);
  EXPECT_EQ(ObjectPointer(matcher).point(*scene_, "stove", {"p"}, "shelf")[0].object, 5);  // no anchor weight: a tie
  const ObjectPointer anchored(matcher, nullptr, 0, 1.0);
  EXPECT_EQ(anchored.point(*scene_, "stove", {"p"})[0].object, 5);  // no anchor named
  const auto pointed = anchored.point(*scene_, "stove", {"p"}, "shelf");
  EXPECT_EQ(pointed[0].object, 6);
  EXPECT_GT(pointed[0].score, ObjectPointer(matcher).point(*scene_, "stove", {"p"})[0].score);  // in the node's evidence too
}

TEST(ObjectTarget, TheAnchorIsTheLandmarkAfterTheTarget) {
  EXPECT_EQ(target_anchor({"laundry room", "trinket", "shelf", "sink"}, "trinket"), "shelf");
  EXPECT_EQ(target_anchor({"entryway", "coffee table"}, "coffee table"), "");
  EXPECT_EQ(target_anchor({"entryway"}, "coffee table"), "");
  EXPECT_EQ(target_anchor({}, ""), "");
}

TEST(ObjectTarget, TheFirstObjectAfterThePlaceIsTheTarget) {
  EXPECT_EQ(target_object("Go to the entryway and clean the coffee table", {"entryway", "coffee table"}), "coffee table");
  EXPECT_EQ(target_object("Go to the laundry room on level 1 and remove the trinket from the shelf",
                          {"laundry room", "level", "trinket", "shelf"}),
            "trinket");
  EXPECT_EQ(target_object("Go to the bedroom with the red chair and fluff the pillow",
                          {"bedroom", "red chair", "pillow"}),
            "pillow");
  EXPECT_EQ(target_object("Clean the sink in the bathroom", {"sink", "bathroom"}), "sink");
  EXPECT_EQ(target_object("Go to the second floor hallway", {"second floor hallway"}), "second floor hallway");
  EXPECT_EQ(target_object("Go", {}), "");
  // What the embedded extractor takes for nouns: the chore's verb, a colour before "and".
  EXPECT_EQ(target_object("Go to the entryway and clean the coffee table", {"entryway", "clean", "coffee table"}),
            "coffee table");
  EXPECT_EQ(target_object("Go to the office and clean the black and white picture of a child",
                          {"office", "clean", "black", "white picture", "child"}),
            "white picture");
  EXPECT_EQ(target_object("go to the lounge and pick up the couch cushion", {"lounge", "pick", "couch cushion"}),
            "couch cushion");
  EXPECT_EQ(target_object("go to the lounge and fix the cushion on the chair", {"lounge", "fix", "cushion", "chair"}),
            "cushion");
  // The first object after the first chore verb (REVERIE train's instructions).
  EXPECT_EQ(target_object("Dust the shelf above the TV in the living room with yellow and blue walls",
                          {"dust", "shelf", "tv", "living room", "yellow", "blue wall"}),
            "shelf");
  EXPECT_EQ(target_object("Go to the bathroom with the black and white tiles and look at the mirror",  // not "and"'s
                          {"bathroom", "black", "white tile", "mirror"}),
            "mirror");
  EXPECT_EQ(target_object("Walk to the bedroom with the red chair and fluff the pillow",  // walking is no chore
                          {"bedroom", "red chair", "pillow"}),
            "pillow");
  EXPECT_EQ(target_object("Clean the bathroom", {"bathroom"}), "bathroom");  // no object: the last landmark
  EXPECT_TRUE(names_a_place("Laundry Room"));
  EXPECT_FALSE(names_a_place("coffee table"));
}

}  // namespace
}  // namespace travel
