#include "common/core/file_bytes.hpp"

#include <fstream>
#include <iterator>

#include "common/core/error.hpp"

namespace travel {

std::string read_file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error("could not open " + path.string() + ": is the path valid?");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw Error("could not read " + path.string());
  return bytes;
}

}  // namespace travel
