#include "common/core/file_bytes.hpp"

#include <gtest/gtest.h>

#include <fstream>

#include "common/core/error.hpp"
#include "tests/support/error_of.hpp"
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

TEST(FileBytes, AReusedBufferHoldsExactlyEachFile) {
  testing::TempDir dir;
  std::ofstream(dir.path() / "long", std::ios::binary) << std::string(100000, 'a');
  std::ofstream(dir.path() / "short", std::ios::binary) << "bc";
  std::ofstream(dir.path() / "empty", std::ios::binary).flush();
  std::string buffer = "left over";
  for (const char* name : {"long", "short", "empty", "long", "short"}) {
    read_file_bytes(dir.path() / name, buffer);
    EXPECT_EQ(buffer, read_file_bytes(dir.path() / name)) << name;
  }
  EXPECT_EQ(buffer, "bc");
  EXPECT_THROW(read_file_bytes(dir.path() / "absent", buffer), Error);
}

TEST(FileBytes, MissingFileIsNamed) {
  testing::TempDir dir;
  const std::string message = testing::error_of([&] { read_file_bytes(dir.path() / "absent.json"); });
  EXPECT_NE(message.find("absent.json"), std::string::npos) << message;
}

TEST(FileBytes, DirectoryIsRefusedNamingIt) {
  testing::TempDir dir;
  const std::string message = testing::error_of([&] { read_file_bytes(dir.path()); });
  EXPECT_NE(message.find(dir.path().string() + ": not a regular file"), std::string::npos) << message;
}

}  // namespace
}  // namespace travel
