#pragma once
// The smallest world for the embedded text backends: seven 3-d word vectors and four viewpoints
// in a line,
//   a: no captions, one object "kitchen#cabinet"
//   b: one caption "a bedroom with a bed" (and, if asked, one of stop words only)
//   c: captions "<kitchen caption>" and "a long hallway"
//   d: nothing observed
#include <filesystem>
#include <memory>
#include <string>

#include "common/env/scene.hpp"
#include "tests/support/word_vectors_file.hpp"

namespace travel::testing {

inline void write_tiny_word_vectors(const std::filesystem::path& path) {
  write_word_vectors(path, {"bedroom", "bed", "kitchen", "stove", "cabinet", "hallway", "long"},
                     {{1, 0, 0}, {0.9f, 0.1f, 0}, {0, 1, 0}, {0.1f, 0.95f, 0}, {0, 0.5f, -0.8660254f}, {0, 0, 1},
                      {0.1f, 0, 1}});
}

inline std::unique_ptr<Scene> tiny_text_scene(const std::string& kitchen_caption = "a kitchen with a stove",
                                              bool stop_word_caption = false) {
  NavGraph graph("tiny", {"a", "b", "c", "d"}, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}, {{0, 1}, {1, 2}, {2, 3}});
  ObservationStore observations;
  observations.at("a").objects.push_back({1, "kitchen#cabinet", {12}, {}});
  auto& b = observations.at("b");
  b.has_captions = true;
  b.captions[0].middle = "a bedroom with a bed";
  if (stop_word_caption) b.captions[1].down = "of the";
  auto& c = observations.at("c");
  c.has_captions = true;
  c.captions[0].middle = kitchen_caption;
  c.captions[1].middle = "a long hallway";
  return std::make_unique<Scene>(std::move(graph), nullptr, std::move(observations));
}

}  // namespace travel::testing
