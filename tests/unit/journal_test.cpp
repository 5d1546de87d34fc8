// The journals that let a killed coordinator or evaluator resume: the append-only line file
// (a torn last line is skipped and cut off), the coordinator's run journal (resumed for the
// same run, replaced for another) and the evaluator's result journal (the last record of a
// sequence wins, read back in sequence order), and base64 both ways.
#include <gtest/gtest.h>

#include <fstream>

#include "common/core/append_log.hpp"
#include "common/core/error.hpp"
#include "common/model_client/base64.hpp"
#include "common/services/result_spool.hpp"
#include "common/services/run_journal.hpp"
#include "tests/support/temp_dir.hpp"

namespace travel {
namespace {

using testing::TempDir;

std::vector<std::string> lines_of(const std::filesystem::path& file) {
  std::vector<std::string> lines;
  AppendLog::scan(file, [&](std::string_view line, uint64_t) { lines.emplace_back(line); });
  return lines;
}

std::string contents(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(AppendLog, AppendsLinesAndSkipsAndCutsATornLastLine) {
  TempDir dir;
  const auto file = dir.path() / "sub" / "log";
  {
    AppendLog log(file, true);
    log.append("first");
    log.append("second");
  }
  EXPECT_EQ(contents(file), "first\nsecond\n");
  std::ofstream(file, std::ios::app) << "thi";  // killed in the middle of a record
  EXPECT_EQ(lines_of(file), (std::vector<std::string>{"first", "second"}));
  std::vector<uint64_t> offsets;
  EXPECT_EQ(AppendLog::scan(file, [&](std::string_view, uint64_t at) { offsets.push_back(at); }), 13u);
  EXPECT_EQ(offsets, (std::vector<uint64_t>{0, 6}));
  {
    AppendLog log(file, false);  // reopened: the torn part goes, the next record is whole
    log.append("third");
  }
  EXPECT_EQ(contents(file), "first\nsecond\nthird\n");
  {
    AppendLog log(file, true);
    log.append("fresh");
  }
  EXPECT_EQ(contents(file), "fresh\n");
  EXPECT_EQ(AppendLog::scan(dir.path() / "missing", [](std::string_view, uint64_t) { FAIL(); }), 0u);
}

TEST(AppendLog, UnwritableDirectoryIsNamed) {
  TempDir dir;
  dir.write("plain-file", "x");
  try {
    AppendLog log(dir.path() / "plain-file" / "log", true);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("plain-file"), std::string::npos) << e.what();
  }
}

v1::RunOptions run_options(const std::string& id, const std::filesystem::path& out) {
  v1::RunOptions o;
  o.set_run_id(id);
  o.set_out_dir(out.string());
  o.set_split("val_seen");
  return o;
}

TEST(RunJournal, ResumesTheSameRunAndReplacesAnother) {
  TempDir dir;
  const auto options = run_options("run-1", dir.path() / "out");
  const auto file = services::journal_file(dir.path() / "j", "run-1", "coordinator");
  EXPECT_EQ(file, dir.path() / "j" / "run-1.coordinator.journal");
  EXPECT_EQ(services::journal_file(dir.path() / "j", "a/b c", "evaluator"), dir.path() / "j" / "a_b_c.evaluator.journal");
  EXPECT_EQ(services::journal_file(dir.path() / "j", ".hidden", "evaluator"), dir.path() / "j" / "_.hidden.evaluator.journal");
  {
    services::RunJournal journal(file, options);
    EXPECT_FALSE(journal.resumed());
    journal.write({0, "ep-0", ""});
    journal.write({2, "ep-2", "landmarks service failed: boom"});
    journal.write({0, "ep-0", ""});  // written twice (an episode run again): once
    journal.sync();
  }
  std::ofstream(file, std::ios::app) << R"({"done":5,"id":"ep)";  // torn
  {
    services::RunJournal journal(file, options);
    EXPECT_TRUE(journal.resumed());
    ASSERT_EQ(journal.finished().size(), 2u);
    EXPECT_EQ(journal.finished()[0].sequence, 0u);
    EXPECT_EQ(journal.finished()[0].episode_id, "ep-0");
    EXPECT_EQ(journal.finished()[1].sequence, 2u);
    EXPECT_EQ(journal.finished()[1].error, "landmarks service failed: boom");
    journal.write({1, "ep-1", ""});
    journal.sync();
  }
  {
    services::RunJournal journal(file, options);
    EXPECT_EQ(journal.finished().size(), 3u);
  }
  // Another run in the same out_dir starts from nothing; so does the same id elsewhere.
  services::RunJournal other(file, run_options("run-2", dir.path() / "out"));
  EXPECT_FALSE(other.resumed());
  EXPECT_TRUE(other.finished().empty());
  EXPECT_EQ(lines_of(file).size(), 1u);
  other.remove();
  EXPECT_FALSE(std::filesystem::exists(file));
}

v1::EpisodeResult result(uint64_t sequence, const std::string& id, const std::string& note) {
  v1::EpisodeResult r;
  r.set_sequence(sequence);
  r.mutable_episode()->set_id(id);
  r.set_note(note);
  r.add_chosen(-1);
  return r;
}

TEST(ResultSpool, KeepsTheLastResultPerSequenceOnDiskAndReadsThemBackInOrder) {
  TempDir dir;
  {
    services::ResultSpool spool(dir.path(), "run-1");
    EXPECT_FALSE(spool.resumed());
    spool.append(result(3, "c", "first try"));
    spool.append(result(1, "a", ""));
    spool.append(result(3, "c", "second try"));
    EXPECT_EQ(spool.size(), 2u);
  }
  std::ofstream(dir.path() / "run-1.evaluator.journal", std::ios::app) << R"({"seq":7,"result":"CgI)";  // torn
  services::ResultSpool spool(dir.path(), "run-1");
  EXPECT_TRUE(spool.resumed());
  spool.append(result(2, "b", ""));
  std::vector<std::string> seen;
  spool.for_each([&](v1::EpisodeResult&& r) { seen.push_back(r.episode().id() + ":" + r.note()); });
  EXPECT_EQ(seen, (std::vector<std::string>{"a:", "b:", "c:second try"}));
  ASSERT_TRUE(spool.read(3));
  EXPECT_EQ(spool.read(3)->note(), "second try");
  EXPECT_FALSE(spool.read(7));

  services::ResultSpool other(dir.path(), "run-2");
  EXPECT_FALSE(other.resumed());
  EXPECT_EQ(other.size(), 0u);
}

TEST(Base64, DecodesWhatItEncodesAndRefusesWhatIsNotBase64) {
  for (const std::string& bytes : {std::string(), std::string("f"), std::string("fo"), std::string("foo"),
                                  std::string("foob"), std::string("\0\xff\x10 binary", 10)})
    EXPECT_EQ(model::base64_decode(model::base64_encode(bytes)), bytes);
  EXPECT_EQ(model::base64_decode("Zm9vYg=="), "foob");
  EXPECT_FALSE(model::base64_decode("Zm9"));
  EXPECT_FALSE(model::base64_decode("Zm9v*g=="));
  EXPECT_FALSE(model::base64_decode("Zg==Zm9v"));
  EXPECT_FALSE(model::base64_decode("Zm=v"));
}

}  // namespace
}  // namespace travel
