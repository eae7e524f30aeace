#include "sim/data_folder.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

namespace gambench::sim {
namespace {

namespace fs = std::filesystem;

// A scratch tree: <root>/prefix/lib/gambench/plugins and <root>/source/{assets,plugins/tasks}.
class DataFolderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("data_folder_test_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    plugins_ = root_ / "prefix/lib/gambench/plugins";
    fs::create_directories(plugins_);
    fs::create_directories(root_ / "source/assets");
    fs::create_directories(root_ / "source/plugins/tasks");
  }
  void TearDown() override { fs::remove_all(root_); }

  fs::path root_;
  fs::path plugins_;
};

TEST_F(DataFolderTest, TheInstalledFolderRelativeToTheBinaryComesFirst) {
  fs::create_directories(root_ / "prefix/share/gambench/assets");
  fs::create_directory_symlink(root_ / "source", root_ / "prefix" / kSourceTreeLink);
  const auto found = data_folder_from(plugins_, "../../../share/gambench/assets", "assets");
  ASSERT_TRUE(found.has_value());
  EXPECT_EQ(*found, (root_ / "prefix/share/gambench/assets").lexically_normal());
}

TEST_F(DataFolderTest, TheBuildTreeFindsTheSourceTreeThroughTheLinkInAParentFolder) {
  fs::create_directory_symlink(root_ / "source", root_ / "prefix" / kSourceTreeLink);
  const auto tasks = data_folder_from(plugins_, "../../../share/gambench/tasks", "plugins/tasks");
  ASSERT_TRUE(tasks.has_value());
  EXPECT_EQ(fs::canonical(*tasks), fs::canonical(root_ / "source/plugins/tasks"));
}

TEST_F(DataFolderTest, NothingWhenNeitherTheInstallNorALinkHasTheFolder) {
  EXPECT_FALSE(data_folder_from(plugins_, "../../../share/gambench/assets", "assets").has_value());
  fs::create_directory_symlink(root_ / "source", root_ / "prefix" / kSourceTreeLink);
  EXPECT_FALSE(data_folder_from(plugins_, "../../../share/gambench/assets", "no_such_folder").has_value());
  EXPECT_FALSE(data_folder_from({}, "../../../share/gambench/assets", "assets").has_value());
}

TEST(BinaryFolderTest, IsTheFolderOfTheExecutableThatHoldsThisCode) {
  EXPECT_EQ(fs::canonical(binary_folder()), fs::canonical(fs::read_symlink("/proc/self/exe").parent_path()));
}

}  // namespace
}  // namespace gambench::sim
