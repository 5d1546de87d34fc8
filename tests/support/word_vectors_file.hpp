#pragma once
// A TRVLGLV1 word-vectors file written from whole rows in memory, for tests; rows are
// normalised on the way out (common/text/glove.hpp's WordVectorsWriter).
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/text/glove.hpp"

namespace travel::testing {

inline void write_word_vectors(const std::filesystem::path& path, const std::vector<std::string>& words,
                               const std::vector<std::vector<float>>& vectors) {
  const size_t dim = vectors.empty() ? 1 : vectors.front().size();
  text::WordVectorsWriter writer(path, static_cast<int>(dim));
  for (size_t i = 0; i < words.size(); ++i) {
    if (vectors.at(i).size() != dim) throw std::invalid_argument("vector of '" + words[i] + "' has the wrong length");
    writer.add(words[i], vectors[i].data());
  }
  writer.finish();
}

}  // namespace travel::testing
