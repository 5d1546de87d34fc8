#include "common/core/file_bytes.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/core/error.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

TEST(FileBytes, ReadsEveryByte) {
  testing::TempDir dir;
  std::string bytes;
  for (unsigned i = 0; i < 300000; ++i) bytes.push_back(static_cast<char>(i * 7919u % 256u));  // includes NULs
  std::ofstream(dir.path() / "blob", std::ios::binary) << bytes;
  EXPECT_EQ(read_file_bytes(dir.path() / "blob"), bytes);
  std::ofstream(dir.path() / "empty", std::ios::binary).flush();
  EXPECT_EQ(read_file_bytes(dir.path() / "empty"), "");
}

TEST(FileBytes, MissingFileIsNamed) {
  testing::TempDir dir;
  try {
    read_file_bytes(dir.path() / "absent.json");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.json"), std::string::npos) << e.what();
  }
}

TEST(FileBytes, DirectoryIsRefusedNamingIt) {
  testing::TempDir dir;
  try {
    read_file_bytes(dir.path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string() + ": not a regular file"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace travel
