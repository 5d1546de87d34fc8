#pragma once
// The paper's Table 1: last-landmark retrieval as mean Precision@k over distinct (scan, last
// landmark) pairs of a run's episodes. A retrieved node is relevant
//   - near the goal: its shortest-path distance to the goal of an episode with that pair is
//     below 3 m (R2R's success radius), or
//   - by name: an object annotated there has the landmark's last word (its head noun) among the
//     words of its name ("kitchen#cabinet" is "kitchen cabinet").
#include <map>
#include <set>
#include <string>
#include <utility>

#include "common/backends/backends.hpp"
#include "common/domain/episode_result.hpp"
#include "common/domain/run_summary.hpp"
#include "common/domain/types.hpp"
#include "common/env/world.hpp"

namespace travel {

struct RetrievalQuery {
  std::string scan;
  std::string landmark;
  std::set<ViewpointId> goals;  // of every episode whose last landmark it is, in that scan
};

// The queries of a run's episodes.jsonl: each episode's last landmark and reference goal.
std::map<std::pair<std::string, std::string>, RetrievalQuery> retrieval_queries(const std::filesystem::path& episodes_jsonl);

// One query's precision at k: (near the goal, by name), each the share of the top k.
std::pair<double, double> precision_at_k(const Scene& scene, const Retriever& retriever, const RetrievalQuery& query,
                                         int k);

RetrievalPrecision mean_precision_at_k(const World& world, const Retriever& retriever,
                                       const std::map<std::pair<std::string, std::string>, RetrievalQuery>& queries,
                                       int k);

// The same at k = 10 from a run's results: each pair's top 10 is the `retrieved_last` its
// episodes carry (the run's retriever's 10 best goals; it ranks by the last landmark alone, as
// the Retriever contract says, so every episode of a pair has the same); the objects are read
// from the world's data root. Results without landmarks, a reference or retrieved_last (failed
// before retrieval) make no pair.
RetrievalPrecision precision_of_results(const World& world, const std::vector<EpisodeResult>& results);

}  // namespace travel
