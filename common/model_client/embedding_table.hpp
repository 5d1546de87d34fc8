#pragma once
// Named embedding vectors from two files side by side:
//   <stem>.npy      float32 [N, D] (see npy_matrix.hpp)
//   <stem>.ids.txt  N lines, line i naming row i (a viewpoint id, or a landmark text)
// Rows are L2-normalised on load, so a dot product is the cosine similarity.
#include <filesystem>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "common/model_client/npy_matrix.hpp"

namespace travel::model {

class EmbeddingTable {
 public:
  // `npy` is the matrix file; the id list is the same path with `.ids.txt` for `.npy`.
  // Throws travel::Error naming the file when either is missing, the counts differ, an id
  // repeats or a row is all zeros.
  static EmbeddingTable load(const std::filesystem::path& npy);
  static std::filesystem::path ids_file(const std::filesystem::path& npy);

  int size() const { return static_cast<int>(rows_.rows()); }
  int dimension() const { return static_cast<int>(rows_.cols()); }
  // -1 when the name has no row.
  int row_of(const std::string& name) const;
  const RowMatrix& rows() const { return rows_; }
  const std::filesystem::path& file() const { return file_; }

 private:
  std::filesystem::path file_;
  RowMatrix rows_;
  std::unordered_map<std::string, int> index_;
};

}  // namespace travel::model
