// The table of representation analyses, from each variant's analysis.json.
#include "pipeline/representation_run.hpp"

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

namespace fs = std::filesystem;

TEST(RepresentationTable, GivesEachVariantsSilhouetteAndRhoWithIntervals) {
  const fs::path dir = fs::temp_directory_path() / "gambench_representation_table";
  fs::remove_all(dir);
  fs::create_directories(dir / "gam");
  fs::create_directories(dir / "plain");
  std::ofstream(dir / "gam" / "analysis.json")
      << R"({"chunks": 2000, "episodes": 96, "silhouette": {"value": 0.41, "low": 0.35, "high": 0.47},
             "rsa": {"task": "put_eggplant", "rho": 0.2852, "low": 0.1, "high": 0.4}})";
  std::ofstream(dir / "plain" / "analysis.json") << R"({"chunks": 1900, "episodes": 96,
             "silhouette": {"value": 0.2, "low": 0.1, "high": 0.3}})";
  const std::string markdown = write_representation_table(dir, {"gam", "plain"});
  EXPECT_THAT(markdown, HasSubstr("| gam | 2000 | 96 | 0.410 [0.350, 0.470] | put_eggplant | 0.285 [0.100, 0.400] |"))
      << markdown;
  EXPECT_THAT(markdown, HasSubstr("| plain | 1900 | 96 | 0.200 [0.100, 0.300] | - | - |")) << markdown;
  EXPECT_TRUE(fs::exists(dir / "representation.md"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace gambench::host
