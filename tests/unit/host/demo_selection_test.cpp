// A row with its own demo counts trains on the first demos of each shared set: the
// selection keeps the first training and held-out demos in order, and refuses a file
// that holds fewer.
#include <filesystem>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "evaluation/training_run.hpp"
#include "files/demo_file.hpp"
#include "../../support/expect_throws_message.hpp"
#include "../../support/synthetic_demos.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;

// Five demos, the last two held out, each told apart by its seed (0..4).
fs::path five_demo_file(const fs::path& dir) {
  const Dataset two = test::synthetic_demos(false);
  Dataset five;
  for (int d = 0; d < 5; ++d) {
    Demo demo = two.demos[static_cast<std::size_t>(d % 2)];
    demo.spec.seed = static_cast<std::uint64_t>(d);
    demo.held_out = d >= 3;
    five.demos.push_back(demo);
  }
  fs::create_directories(dir);
  write_demo_file(dir / "five.hdf5", {"stack_block", five.demos[0].instruction, {}, {}}, five);
  return dir / "five.hdf5";
}

std::vector<std::uint64_t> seeds_of(const Dataset& data) {
  std::vector<std::uint64_t> seeds;
  for (const auto& demo : data.demos) seeds.push_back(demo.spec.seed);
  return seeds;
}

class DemoSelectionTest : public ::testing::Test {
 protected:
  // One folder per test: ctest runs the tests of this suite at once, in separate processes.
  void SetUp() override {
    file_ = five_demo_file(fs::temp_directory_path() /
                           ("gambench_demo_selection_" +
                            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name())));
  }
  void TearDown() override { fs::remove_all(file_.parent_path()); }
  fs::path file_;
};

TEST_F(DemoSelectionTest, NoSelectionKeepsEveryDemoUnderTheFilesKey) {
  const Dataset all = read_demo_files({file_});
  EXPECT_EQ(seeds_of(all), (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(all.key, file_content_key({file_}));
}

TEST_F(DemoSelectionTest, KeepsTheFirstTrainingAndHeldOutDemosInOrder) {
  const Dataset first = read_demo_files({file_}, {2, 1});
  EXPECT_EQ(seeds_of(first), (std::vector<std::uint64_t>{0, 1, 3}));
  EXPECT_FALSE(first.demos[1].held_out);
  EXPECT_TRUE(first.demos[2].held_out);
  EXPECT_NE(first.key, file_content_key({file_}));  // the checkpoint records what it saw
  EXPECT_NE(first.key, read_demo_files({file_}, {3, 1}).key);
  EXPECT_EQ(seeds_of(read_demo_files({file_}, {3, 2})), (std::vector<std::uint64_t>{0, 1, 2, 3, 4}));
}

TEST_F(DemoSelectionTest, AFileWithTooFewDemosIsNamed) {
  GAMBENCH_EXPECT_THROWS_MESSAGE(read_demo_files({file_}, {4, 2}), std::runtime_error,
                                 ::testing::StrEq("demo file " + file_.string() + " holds 3 training demos; 4 are asked for"));
  GAMBENCH_EXPECT_THROWS_MESSAGE(read_demo_files({file_}, {1, 3}), std::runtime_error,
                                 ::testing::StrEq("demo file " + file_.string() + " holds 2 held-out demos; 3 are asked for"));
}

}  // namespace
}  // namespace gambench::host
