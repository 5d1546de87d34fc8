#include "common/model_client/embedding_table.hpp"

#include <fstream>

#include "common/core/error.hpp"

namespace travel::model {

std::filesystem::path EmbeddingTable::ids_file(const std::filesystem::path& npy) {
  std::filesystem::path ids = npy;
  ids.replace_extension(".ids.txt");
  return ids;
}

EmbeddingTable EmbeddingTable::load(const std::filesystem::path& npy) {
  EmbeddingTable table;
  table.file_ = npy;
  table.rows_ = read_npy_matrix(npy);
  const auto ids = ids_file(npy);
  std::ifstream in(ids);
  if (!in) throw Error("could not open " + ids.string() + " (the id list beside " + npy.string() + "): is the path valid?");
  std::string line;
  int row = 0;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!table.index_.emplace(line, row).second)
      throw Error(ids.string() + ": '" + line + "' is listed twice");
    ++row;
  }
  if (row != table.rows_.rows())
    throw Error(ids.string() + " names " + std::to_string(row) + " rows but " + npy.string() + " has " +
                std::to_string(table.rows_.rows()));
  for (int i = 0; i < table.rows_.rows(); ++i) {
    const float norm = table.rows_.row(i).norm();
    if (!(norm > 0)) throw Error(npy.string() + ": row " + std::to_string(i) + " is all zeros (or not finite)");
    table.rows_.row(i) /= norm;
  }
  return table;
}

int EmbeddingTable::row_of(const std::string& name) const {
  const auto it = index_.find(name);
  return it == index_.end() ? -1 : it->second;
}

}  // namespace travel::model
