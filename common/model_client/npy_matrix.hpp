#pragma once
// Reads a 2-D little-endian float32 NumPy array (`.npy`, format 1.0-3.0, C order): what
// `numpy.save(path, x.astype(np.float32))` writes for x of shape [N, D].
#include <Eigen/Core>
#include <filesystem>

namespace travel::model {

using RowMatrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Throws travel::Error naming the file and what about it is not [N, D] float32.
RowMatrix read_npy_matrix(const std::filesystem::path& file);

}  // namespace travel::model
