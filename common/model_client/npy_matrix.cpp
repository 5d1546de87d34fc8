#include "common/model_client/npy_matrix.hpp"

#include <cstdint>
#include <fstream>
#include <regex>
#include <string>

#include "common/core/error.hpp"

namespace travel::model {

RowMatrix read_npy_matrix(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error("could not open " + file.string() + ": is the path valid?");
  const auto fail = [&](const std::string& what) -> Error { return Error(file.string() + ": " + what); };
  char magic[8];
  if (!in.read(magic, 8) || std::string(magic, 6) != "\x93NUMPY") throw fail("not a NumPy .npy file");
  const int major = static_cast<unsigned char>(magic[6]);
  uint32_t header_size = 0;
  if (major == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    header_size = b[0] | (b[1] << 8);
  } else if (major == 2 || major == 3) {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    header_size = b[0] | (b[1] << 8) | (b[2] << 16) | (uint32_t(b[3]) << 24);
  } else {
    throw fail(".npy format version " + std::to_string(major) + " is not supported");
  }
  std::string header(header_size, '\0');
  if (!in.read(header.data(), header_size)) throw fail("truncated .npy header");

  std::smatch m;
  if (!std::regex_search(header, m, std::regex(R"('descr'\s*:\s*'([^']*)')")) || m[1] != "<f4")
    throw fail("dtype must be little-endian float32 ('<f4'), header says " + header);
  if (std::regex_search(header, m, std::regex(R"('fortran_order'\s*:\s*True)")))
    throw fail("the array is in Fortran order; save it C-ordered (np.ascontiguousarray)");
  if (!std::regex_search(header, m, std::regex(R"('shape'\s*:\s*\(\s*(\d+)\s*,\s*(\d+)\s*\))")))
    throw fail("shape must be 2-D [N, D], header says " + header);
  const long rows = std::stol(m[1]), cols = std::stol(m[2]);

  RowMatrix matrix(rows, cols);
  const std::streamsize bytes = static_cast<std::streamsize>(rows) * cols * sizeof(float);
  if (!in.read(reinterpret_cast<char*>(matrix.data()), bytes))
    throw fail("holds fewer than the " + std::to_string(rows) + " x " + std::to_string(cols) + " floats its header promises");
  return matrix;
}

}  // namespace travel::model
