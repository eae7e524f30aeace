// gambench analyze as a user runs it: every chunk of every evaluation episode recorded
// with its embedding and the SAF canonical shape of what was executed, and a policy
// without an embedding refused by name; the analysis re-drawn from the chunk file
// alone, as `gambench report` does for a results folder.
#include <H5Cpp.h>
#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "command_runner.hpp"
#include "pipeline/representation_run.hpp"

namespace gambench::test {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

class AnalyzeCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gambench_analyze_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const CommandRun collected = run("collect --task fixture_task --episodes 2 --out " + (dir_ / "demos.hdf5").string() +
                                     plugins_);
    ASSERT_EQ(collected.exit_code, 0) << collected.output;
  }
  void TearDown() override { fs::remove_all(dir_); }
  CommandRun train_and_analyze(const std::string& set, const std::string& tasks = " --task fixture_task") {
    const CommandRun trained = run("train --policy fixture_policy --data " + (dir_ / "demos.hdf5").string() + " --out " +
                                   (dir_ / "ck").string() + " --set horizon=4 " + set + plugins_);
    EXPECT_EQ(trained.exit_code, 0) << trained.output;
    return run("analyze --policy fixture_policy --checkpoint " + (dir_ / "ck").string() + tasks + " --out " +
               (dir_ / "analysis").string() + plugins_);
  }
  static std::vector<hsize_t> dims_of(H5::H5File& file, const std::string& name) {
    const H5::DataSpace space = file.openDataSet(name).getSpace();
    std::vector<hsize_t> dims(static_cast<std::size_t>(space.getSimpleExtentNdims()));
    space.getSimpleExtentDims(dims.data());
    return dims;
  }
  fs::path dir_;
  const std::string plugins_ = std::string(" --plugin-dir ") + GAMBENCH_TEST_FIXTURE_PLUGIN_DIR;
};

TEST_F(AnalyzeCommand, RecordsEveryFullChunkWithItsEmbeddingAndCanonicalShape) {
  GAMBENCH_SKIP_WITHOUT_SAF_TOOL();
  const CommandRun r = train_and_analyze("");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // fixture_task: 4 grid episodes of 20 steps, chunks of 4: five per episode.
  EXPECT_THAT(r.output, HasSubstr("20 chunks of 4 episodes (0 cut short")) << r.output;
  H5::H5File file((dir_ / "analysis" / "chunks.h5").string(), H5F_ACC_RDONLY);
  EXPECT_EQ(dims_of(file, "embedding"), (std::vector<hsize_t>{20, 3}));  // the observed end-effector position
  EXPECT_EQ(dims_of(file, "executed"), (std::vector<hsize_t>{20, 4, 7}));
  EXPECT_EQ(dims_of(file, "canonical"), (std::vector<hsize_t>{20, 4, 7}));
  for (const char* name : {"task_index", "grid_index", "noise_seed", "replan", "step", "episode_success"}) {
    EXPECT_EQ(dims_of(file, name), (std::vector<hsize_t>{20})) << name;
  }
  std::int64_t length = 0;
  file.openAttribute("chunk_length").read(H5::PredType::NATIVE_INT64, &length);
  EXPECT_EQ(length, 4);
  std::vector<std::int64_t> replans(20);
  file.openDataSet("replan").read(replans.data(), H5::PredType::NATIVE_INT64);
  EXPECT_EQ(replans[0], 0);
  EXPECT_EQ(replans[4], 4);
  EXPECT_EQ(replans[5], 0);  // the next episode
}

TEST_F(AnalyzeCommand, APolicyWithoutAnEmbeddingIsRefusedByName) {
  const CommandRun r = train_and_analyze("embedding=false");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_THAT(r.output, HasSubstr("gambench: policy 'fixture_policy' exposes no embedding (its Policy::embedding() was empty "
                          "after act()): there is nothing to analyse"))
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "analysis" / "chunks.h5"));
}

// A results folder keeps each analysis's chunk file; re-drawing needs nothing else (the
// checkpoint and the plugins are gone) and gives the same numbers.
TEST_F(AnalyzeCommand, AnAnalysisRedrawsFromItsChunkFileAlone) {
  GAMBENCH_SKIP_WITHOUT_SAF_TOOL();
  const CommandRun r = train_and_analyze("", " --task fixture_task --task fixture_task_b");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path results = dir_ / "results", kept = results / "representation" / "fixture";
  fs::create_directories(kept.parent_path());
  fs::rename(dir_ / "analysis", kept);
  fs::remove_all(dir_ / "ck");
  const auto read_analysis = [&kept] {
    std::ifstream in(kept / "analysis.json");
    return nlohmann::json::parse(in, nullptr, false);
  };
  const nlohmann::json first = read_analysis();
  ASSERT_FALSE(first.is_discarded()) << r.output;
  for (const auto& entry : fs::directory_iterator(kept)) {
    if (entry.path().filename() != "chunks.h5") fs::remove(entry.path());
  }
  fs::create_directories(results / "representation" / "lost");  // a folder from before chunk files were kept

  const host::RepresentationOutcome redrawn = host::redraw_representation_analyses(results);
  EXPECT_EQ(redrawn.analysed, (std::vector<std::string>{"fixture"}));
  ASSERT_EQ(redrawn.problems.size(), 1u);
  EXPECT_EQ(redrawn.problems[0], "lost: no chunk file at " + (results / "representation" / "lost" / "chunks.h5").string() +
                                     " (recorded before chunk files were kept; 'gambench run' records it again)");
  const nlohmann::json again = read_analysis();
  ASSERT_FALSE(again.is_discarded());
  EXPECT_EQ(again["chunks"], 40);  // two tasks x 4 grid episodes x 5 chunks
  EXPECT_EQ(again["silhouette"], first["silhouette"]);
  EXPECT_TRUE(fs::exists(kept / "tsne.png"));
  EXPECT_TRUE(fs::exists(results / "representation" / "representation.md"));
}

}  // namespace
}  // namespace gambench::test
