// The pointer's geometric prior: counted by the instruction's target word on training episodes,
// it tells apart objects whose captions agree by how the named kind of object looks in its boxes.
#include "common/backends/pointer_prior.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "common/backends/backend_factory.hpp"
#include "common/backends/object_pointer.hpp"
#include "common/core/error.hpp"
#include "common/domain/landmark_extractor.hpp"
#include "common/pipeline/run_options.hpp"
#include "tests/support/error_of.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/tiny_text_scene.hpp"

namespace travel {
namespace {

namespace fs = std::filesystem;

// A picture hangs high (looking up, a flat box); a rug lies low (looking down, a wide box).
const ObjectSighting kPicture{1, "", {25}, {{260, 300, 120, 80}}};
const ObjectSighting kRug{2, "", {1}, {{100, 300, 440, 120}}};

// Its landmarks are the instruction's words.
class WordsExtractor : public LandmarkExtractor {
 public:
  std::vector<std::string> extract(const std::string& instruction) const override {
    std::vector<std::string> words;
    std::istringstream in(instruction);
    for (std::string w; in >> w;) words.push_back(w);
    return words;
  }
};

Episode episode(const std::string& instruction, int target) {
  Episode e;
  e.scan = "s";
  e.instruction = instruction;
  e.reference = {"a", "g"};
  e.task = Task::kReverie;
  e.target_object = target;
  return e;
}

PointerPrior fitted() {
  ObservationStore objects;
  objects.at("g").objects = {kPicture, kRug};
  std::vector<Episode> episodes;
  for (int i = 0; i < 4; ++i) {
    episodes.push_back(episode("dust picture", 1));
    episodes.push_back(episode("clean rug", 2));
  }
  episodes.push_back(episode("clean vase", 3));  // not seen at its goal: not counted
  std::map<std::string, ObservationStore> by_scan;
  by_scan.emplace("s", std::move(objects));
  return PointerPrior::fit(episodes, WordsExtractor(), by_scan);
}

TEST(PointerPrior, BinsTellAHighFlatBoxFromALowWideOne) {
  const auto picture = PointerPrior::bins_of(kPicture, 1), rug = PointerPrior::bins_of(kRug, 1);
  EXPECT_EQ(picture[0], 2);  // the row of its largest box: up
  EXPECT_EQ(rug[0], 0);      // down
  EXPECT_GT(picture[1], rug[1]);  // elevation
  EXPECT_LT(picture[3], rug[3]);  // aspect: the rug's box is wider for its height
  EXPECT_EQ(PointerPrior::bins_of(kPicture, 7)[5], 3);  // log2(7 + 1) viewpoints see it
  EXPECT_EQ(PointerPrior::word_of("coffee tables"), "table");
  EXPECT_EQ(PointerPrior::word_of(""), "");
}

TEST(PointerPrior, ATargetWordPrefersTheGeometryOfTheObjectsItNamed) {
  const PointerPrior prior = fitted();
  const auto picture = PointerPrior::bins_of(kPicture, 1), rug = PointerPrior::bins_of(kRug, 1);
  EXPECT_GT(prior.log_ratio("picture", picture), 0);
  EXPECT_LT(prior.log_ratio("picture", rug), 0);
  EXPECT_GT(prior.log_ratio("rug", rug), prior.log_ratio("rug", picture));
  EXPECT_EQ(prior.log_ratio("vase", picture), 0);  // never a counted target: no preference
}

TEST(PointerPrior, ItsTextFormReadsBackTheSame) {
  const PointerPrior prior = fitted();
  const auto back = PointerPrior::parse(prior.serialize());
  ASSERT_TRUE(back);
  EXPECT_EQ(back->serialize(), prior.serialize());
  EXPECT_DOUBLE_EQ(back->log_ratio("picture", PointerPrior::bins_of(kRug, 1)),
                   prior.log_ratio("picture", PointerPrior::bins_of(kRug, 1)));
  EXPECT_FALSE(PointerPrior::parse("picture\tt\t1\t0 1\n"));
  EXPECT_FALSE(PointerPrior::parse(""));
}

TEST(PointerPrior, ThePointerChoosesByItAmongObjectsOfOneCaption) {
  testing::TempDir dir;
  testing::write_tiny_word_vectors(dir.path() / "vectors.bin");
  ObservationStore observations;
  auto& g = observations.at("g");
  g.has_captions = true;
  g.captions[0].down = g.captions[0].top = "a stove";  // both objects lie in captions of sector 0
  g.objects = {kPicture, kRug};
  g.objects[0].views = {24};  // heading 0, looking up
  g.objects[1].views = {0};   // heading 0, looking down
  const Scene scene(NavGraph("s", {"g"}, {{0, 0, 0}}, {}), nullptr, std::move(observations));
  EmbeddedTextOptions options;
  options.word_vectors = dir.path() / "vectors.bin";
  const auto matcher = std::make_shared<const PhraseMatcher>(options);
  const auto prior = std::make_shared<const PointerPrior>(fitted());
  const auto plain = ObjectPointer(matcher).point(scene, "picture", {"g"});
  const auto with_prior = ObjectPointer(matcher, prior, 0.05).point(scene, "picture", {"g"});
  ASSERT_EQ(plain.size(), 1u);
  ASSERT_EQ(with_prior.size(), 1u);
  EXPECT_EQ(plain[0].object, 2);  // the captions agree: the larger box
  EXPECT_EQ(with_prior[0].object, 1);
  EXPECT_GT(with_prior[0].score, plain[0].score);  // the node's evidence counts it too
  EXPECT_EQ(ObjectPointer(matcher, prior, 0.05).point(scene, "rug", {"g"})[0].object, 2);
}

void write(const fs::path& file, const std::string& text) {
  fs::create_directories(file.parent_path());
  std::ofstream(file, std::ios::trunc) << text;
}

TEST(PointerPrior, ItIsCountedOnceOnADataRootsReverieTrainAndKept) {
  testing::TempDir dir;
  const fs::path root = dir.path() / "data", cache = dir.path() / "cache";
  EXPECT_NE(testing::error_of([&] { counted_pointer_prior(DataRoot(root), cache); }).find("REVERIE_train.json"), std::string::npos);
  write(root / "reverie" / "REVERIE_train.json",
        R"([{"id": "7_1", "path_id": 7, "objId": 1, "scan": "s", "path": ["a", "g"], "heading": 0,
             "instructions": ["Go to the hallway and dust the picture"]}])");
  write(root / "observations" / "objects" / "s.json",
        R"({"g": [{"id": 1, "name": "picture", "views": [25], "boxes": [[260, 300, 120, 80]]},
                  {"id": 2, "name": "rug", "views": [1], "boxes": [[100, 300, 440, 120]]}]})");
  const PointerPrior counted = counted_pointer_prior(DataRoot(root), cache);
  EXPECT_GT(counted.log_ratio("picture", PointerPrior::bins_of(kPicture, 1)), 0);
  ASSERT_EQ(std::distance(fs::directory_iterator(cache), fs::directory_iterator()), 1);
  const fs::path kept = fs::directory_iterator(cache)->path();
  std::ifstream in(kept);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, counted.serialize());
  EXPECT_EQ(counted_pointer_prior(DataRoot(root), cache).serialize(), counted.serialize());
}

TEST(PointerPrior, ItsOptionsAreReadAndCheckedAndShowInTheRunsOptions) {
  const auto options_of = [](const std::string& retrieval) {
    return pointer_options(parse_config("backends: {retrieval: {kind: embedded" + retrieval + "}}", "p.yaml"));
  };
  EXPECT_FALSE(options_of("").prior);
  EXPECT_TRUE(options_of(", pointer_prior_from: reverie").prior);
  EXPECT_EQ(options_of(", pointer_prior_from: reverie").prior_weight, PointerOptions::kDefaultWeight);
  EXPECT_EQ(options_of(", pointer_prior_from: reverie, pointer_prior_weight: 0.1").prior_weight, 0.1);
  EXPECT_NE(testing::error_of([&] { options_of(", pointer_prior_from: r2r"); })
                .find("backends.retrieval.pointer_prior_from 'r2r'"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] { options_of(", pointer_prior_from: reverie, pointer_prior_weight: much"); })
                .find("backends.retrieval.pointer_prior_weight has the wrong type"),
            std::string::npos);
  EXPECT_NE(testing::error_of([&] { options_of(", pointer_prior_weight: 0.1"); })
                .find("backends.retrieval.pointer_prior_weight is set without pointer_prior_from"),
            std::string::npos);
  EXPECT_EQ(options_of("").anchor_weight, 0);
  EXPECT_EQ(options_of(", pointer_anchor_weight: 1").anchor_weight, 1);
  EXPECT_NE(testing::error_of([&] { options_of(", pointer_anchor_weight: .nan"); })
                .find("backends.retrieval.pointer_anchor_weight is not a number"),
            std::string::npos);
  const auto entries = run_options(parse_config(
      "backends: {retrieval: {kind: embedded, pointer_prior_from: reverie, pointer_anchor_weight: 1}}", "p.yaml"));
  EXPECT_EQ(entries.at("backends.retrieval.pointer_prior_from"), "reverie");
  EXPECT_EQ(entries.at("backends.retrieval.pointer_anchor_weight"), "1");
  const auto plain = run_options(parse_config("{}", "p.yaml"));
  EXPECT_EQ(plain.count("backends.retrieval.pointer_prior_from"), 0u);
  EXPECT_EQ(plain.count("backends.retrieval.pointer_anchor_weight"), 0u);
}

}  // namespace
}  // namespace travel
