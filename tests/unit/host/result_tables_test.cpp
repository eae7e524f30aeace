#include "report/result_tables.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>

#include <gambench/atomic_write.hpp>
#include "plugin_loading/plugin_registry.hpp"
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

TEST(RateCell, ShowsRateIntervalAndTrials) {
  EXPECT_EQ(format_rate_cell(9, 10), "90.0 [59.6, 98.2] (10)");
  EXPECT_EQ(format_rate_cell(14, 20), "70.0 [48.1, 85.5] (20)");
  EXPECT_EQ(format_rate_cell(0, 0), "0.0 [0.0, 100.0] (0)");
}

TEST(Markdown, RendersHeaderSeparatorAndEscapedCells) {
  const TextTable table{{"Method", "spoon"}, {{"GAM", "90.0 [59.6, 98.2] (10)"}, {"a|b", "x"}}};
  EXPECT_EQ(render_markdown(table),
            "| Method | spoon |\n| --- | ---: |\n| GAM | 90.0 [59.6, 98.2] (10) |\n| a\\|b | x |\n");
}

TEST(Markdown, RefusesRaggedRows) {
  const TextTable table{{"a", "b"}, {{"only one"}}};
  GAMBENCH_EXPECT_THROWS_MESSAGE(render_markdown(table), std::invalid_argument,
                                 ::testing::StrEq("table row has 1 cells, header has 2"));
}

TEST(Csv, QuotesOnlyFieldsThatNeedIt) {
  const TextTable table{{"name", "note"}, {{"plain", "a, b"}, {"quote\"d", "line\nbreak"}}};
  EXPECT_EQ(render_csv(table), "name,note\nplain,\"a, b\"\n\"quote\"\"d\",\"line\nbreak\"\n");
}

class TempDir : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gambench_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

using JsonResult = TempDir;

TEST_F(JsonResult, HasTheContextBlockBeforeTheData) {
  RunContext context;
  context.command = "gambench test";
  context.config = {{"k", 1}};
  context.seeds = {0, 1};
  context.end = context.start + std::chrono::seconds(3);
  write_json_result(dir_ / "r.json", context, {{"cells", 5}});
  std::ifstream in(dir_ / "r.json");
  const auto doc = nlohmann::json::parse(in);
  const auto& c = doc.at("context");
  EXPECT_EQ(c.at("schema_version"), kResultSchemaVersion);
  EXPECT_EQ(c.at("build_fingerprint"), PluginRegistry::host_fingerprint());
  EXPECT_EQ(c.at("command"), "gambench test");
  EXPECT_EQ(c.at("config").at("k"), 1);
  EXPECT_DOUBLE_EQ(c.at("wall_seconds").get<double>(), 3.0);
  EXPECT_EQ(c.at("git_commit").get<std::string>().size() > 0, true);
  for (const char* key : {"host", "start_time", "end_time", "git_dirty", "seeds", "gambench_version"}) {
    EXPECT_TRUE(c.contains(key)) << key;
  }
  EXPECT_EQ(doc.at("data").at("cells"), 5);
}

using AtomicWrite = TempDir;

TEST_F(AtomicWrite, ReplacesTheFileAndLeavesNoTemporary) {
  write_file_atomically(dir_ / "sub" / "a.txt", "first");
  write_file_atomically(dir_ / "sub" / "a.txt", "second");
  std::ifstream in(dir_ / "sub" / "a.txt");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "second");
  int files = 0;
  for ([[maybe_unused]] const auto& entry : fs::directory_iterator(dir_ / "sub")) ++files;
  EXPECT_EQ(files, 1);
}

TEST(ConfigJson, KeepsTypes) {
  Config config;
  config.set("a", std::int64_t{3}, "default");
  config.set("b", 0.5, "default");
  config.set("c", std::vector<std::string>{"x"}, "default");
  EXPECT_EQ(to_json(config).dump(), R"({"a":3,"b":0.5,"c":["x"]})");
}

}  // namespace
}  // namespace gambench::host
