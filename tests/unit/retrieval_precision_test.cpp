// The paper's Table 1 measure: precision of the top k against the goals of a (scan, last
// landmark) pair and by object name, on the tiny scene (viewpoints a..d one metre apart).
#include <gtest/gtest.h>

#include <fstream>

#include "common/core/error.hpp"
#include "common/eval/retrieval_precision.hpp"
#include "tests/support/temp_dir.hpp"
#include "tests/support/tiny_text_scene.hpp"

namespace travel {
namespace {

// Answers a fixed ranking, whatever it is asked.
class FixedRetriever : public Retriever {
 public:
  explicit FixedRetriever(std::vector<ViewpointId> order) : order_(std::move(order)) {}
  std::vector<ScoredNode> retrieve(const Scene&, const std::vector<std::string>&, int k) const override {
    std::vector<ScoredNode> out;
    for (size_t i = 0; i < order_.size() && static_cast<int>(i) < k; ++i) out.push_back({order_[i], 1.0 / (i + 1)});
    return out;
  }

 private:
  std::vector<ViewpointId> order_;
};

TEST(RetrievalPrecision, NearTheGoalIsBelowThreeMetresAndByNameIsTheHeadNoun) {
  const auto scene = testing::tiny_text_scene();
  const FixedRetriever retriever({"a", "b", "c", "d"});
  // d is 3 m from a (not below 3), 2 from b, 1 from c; only a has an object, "kitchen#cabinet".
  const RetrievalQuery query{"tiny", "the old Cabinet", {"d"}};
  EXPECT_EQ(precision_at_k(*scene, retriever, query, 4), (std::pair<double, double>{0.75, 0.25}));
  EXPECT_EQ(precision_at_k(*scene, retriever, query, 2), (std::pair<double, double>{0.5, 0.5}));
  // Fewer nodes than k count as misses.
  EXPECT_EQ(precision_at_k(*scene, retriever, query, 10), (std::pair<double, double>{0.3, 0.1}));
  // Either goal of the pair makes a node relevant.
  EXPECT_EQ(precision_at_k(*scene, retriever, {"tiny", "kitchen", {"a", "d"}}, 4).first, 1.0);
  EXPECT_EQ(precision_at_k(*scene, retriever, {"tiny", "kitchen", {"a", "d"}}, 4).second, 0.25);
  EXPECT_EQ(precision_at_k(*scene, retriever, {"tiny", "sofa", {"a"}}, 4).second, 0.0);
}

TEST(RetrievalPrecision, QueriesAreTheDistinctScanAndLastLandmarkPairsOfARun) {
  testing::TempDir dir;
  const auto file = dir.path() / "episodes.jsonl";
  std::ofstream(file) << R"({"scan": "s", "landmarks": ["hall", "sink"], "reference": ["x", "g1"]})" "\n"
                      << R"({"scan": "s", "landmarks": ["sink"], "reference": ["y", "g2"]})" "\n"
                      << R"({"scan": "t", "landmarks": ["sink"], "reference": ["z", "g3"]})" "\n"
                      << R"({"scan": "s", "landmarks": [], "reference": ["x", "g4"], "error": "failed"})" "\n";
  const auto queries = retrieval_queries(file);
  ASSERT_EQ(queries.size(), 2u);
  EXPECT_EQ(queries.at({"s", "sink"}).goals, (std::set<ViewpointId>{"g1", "g2"}));
  EXPECT_EQ(queries.at({"t", "sink"}).goals, (std::set<ViewpointId>{"g3"}));

  std::ofstream(file, std::ios::app) << "{not json\n";
  try {
    retrieval_queries(file);
    FAIL() << "expected travel::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("episodes.jsonl:5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace travel
