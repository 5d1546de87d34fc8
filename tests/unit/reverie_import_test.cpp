// REVERIE's BBox files regrouped into the objects format: the published sample gives exactly the
// shared data root's objects files, and each bad input is refused naming the file.
#include "common/env/reverie_import.hpp"

#include <gtest/gtest.h>

#include "common/core/error.hpp"
#include "common/core/file_bytes.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

std::string error_of(const std::filesystem::path& dir) {
  try {
    import_reverie_bboxes(dir);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(ReverieImport, TheSampleGivesTheSharedObjectsFilesValueForValue) {
  const auto data = testing::shared_data_root();
  if (data.empty()) GTEST_SKIP() << "no shared R2R data (set TRAVEL_DATA_ROOT or put it at ../shared/data)";
  const auto sample = data.parent_path() / "data-sources" / "reverie-bbox-sample";
  if (!std::filesystem::is_directory(sample)) GTEST_SKIP() << "no " << sample.string();
  const auto per_scan = import_reverie_bboxes(sample);
  ASSERT_EQ(per_scan.size(), 2u);
  for (const auto& [scan, objects] : per_scan) {
    const auto expected = nlohmann::json::parse(read_file_bytes(data / "observations" / "objects" / (scan + ".json")));
    EXPECT_EQ(objects, expected) << scan;
  }
}

TEST(ReverieImport, ObjectsAreInAscendingIdOrderWithViewsAndBoxes) {
  testing::TempDir dir;
  dir.write("bbox/scanA_vp1.json",
            R"({"vp1": {"12": {"name": "sink", "visible_pos": [3], "bbox2d": [[1, 2, 3, 4]], "obj_id": 12},
                        "7": {"name": "door", "visible_pos": [], "bbox2d": []}}})");
  const auto per_scan = import_reverie_bboxes(dir.path() / "bbox");
  EXPECT_EQ(per_scan.at("scanA"),
            nlohmann::json::parse(R"({"vp1": [{"id": 7, "name": "door", "views": [], "boxes": []},
                                            {"id": 12, "name": "sink", "views": [3], "boxes": [[1, 2, 3, 4]]}]})"));
}

TEST(ReverieImport, BadFilesAreRefusedNamingTheFileAndObject) {
  testing::TempDir dir;
  dir.write("a/nounderscore.json", "{}");
  EXPECT_NE(error_of(dir.path() / "a").find("nounderscore.json: the name is not <scan>_<viewpoint>.json"), std::string::npos);
  dir.write("b/s_v.json", "{\"v\": ");
  EXPECT_NE(error_of(dir.path() / "b").find("s_v.json is not JSON (at byte"), std::string::npos) << error_of(dir.path() / "b");
  dir.write("c/s_v.json", R"({"v": {"3": {"name": "bed", "visible_pos": [1, 2], "bbox2d": [[0, 0, 1, 1]]}}})");
  EXPECT_NE(error_of(dir.path() / "c").find("viewpoint v, object 3 has 2 views but 1 boxes"), std::string::npos)
      << error_of(dir.path() / "c");
  dir.write("d/s_v.json", R"({"v": {"x": {"name": "bed", "visible_pos": [], "bbox2d": []}}})");
  EXPECT_NE(error_of(dir.path() / "d").find("object x: the object id is not a number"), std::string::npos);
  dir.write("e/s_v.json", R"({"v": {"4": {"visible_pos": [], "bbox2d": []}}})");
  EXPECT_NE(error_of(dir.path() / "e").find("object 4 has no \"name\""), std::string::npos);
  EXPECT_NE(error_of(dir.path() / "missing").find("is not a directory"), std::string::npos);
}

}  // namespace
}  // namespace travel
