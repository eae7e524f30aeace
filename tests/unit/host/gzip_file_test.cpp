#include "files/gzip_file.hpp"

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <gambench/atomic_write.hpp>
#include "../../support/expect_throws_message.hpp"
#include "report/recorded_episodes.hpp"

namespace gambench::host {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

class GzipFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("gambench_gzip_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  static std::string lines(int count) {
    std::string text;
    for (int i = 0; i < count; ++i) text += R"({"variant":"gam","index":)" + std::to_string(i) + "}\n";
    return text;
  }
  fs::path dir_;
};

TEST_F(GzipFile, RoundTripIsLosslessAndCompresses) {
  const std::string text = lines(2000);
  write_gzip_file_atomically(dir_ / "e.gz", text);
  EXPECT_EQ(read_gzip_file(dir_ / "e.gz"), text);
  EXPECT_LT(fs::file_size(dir_ / "e.gz") * 5, text.size());
  write_gzip_file_atomically(dir_ / "empty.gz", "");
  EXPECT_EQ(read_gzip_file(dir_ / "empty.gz"), "");
}

// Results are committed: the same episodes must give the same bytes, with no time or
// name in the header.
TEST_F(GzipFile, CompressionIsDeterministicWithAnEmptyHeader) {
  const std::string once = gzip_compress(lines(300)), twice = gzip_compress(lines(300));
  EXPECT_EQ(once, twice);
  ASSERT_GT(once.size(), 10u);
  EXPECT_EQ(static_cast<unsigned char>(once[0]), 0x1f);
  EXPECT_EQ(static_cast<unsigned char>(once[1]), 0x8b);
  EXPECT_EQ(once.substr(3, 5), std::string(5, '\0'));  // flags 0, modification time 0
}

TEST_F(GzipFile, APlainFileReadsAsItIs) {
  write_file_atomically(dir_ / "plain.jsonl", lines(3));
  EXPECT_EQ(read_gzip_file(dir_ / "plain.jsonl"), lines(3));
}

TEST_F(GzipFile, TruncatedCorruptAndMissingFilesAreNamed) {
  const std::string compressed = gzip_compress(lines(2000));
  write_file_atomically(dir_ / "cut.gz", compressed.substr(0, compressed.size() / 2));
  GAMBENCH_EXPECT_THROWS_MESSAGE(read_gzip_file(dir_ / "cut.gz"), std::runtime_error,
                                 HasSubstr((dir_ / "cut.gz").string() + ": corrupt gzip file"));
  std::string flipped = compressed;
  flipped[compressed.size() / 2] = static_cast<char>(~flipped[compressed.size() / 2]);
  write_file_atomically(dir_ / "flipped.gz", flipped);
  GAMBENCH_EXPECT_THROWS_MESSAGE(read_gzip_file(dir_ / "flipped.gz"), std::runtime_error,
                                 HasSubstr((dir_ / "flipped.gz").string() + ": corrupt gzip file"));
  GAMBENCH_EXPECT_THROWS_MESSAGE(read_gzip_file(dir_ / "none.gz"), std::runtime_error,
                                 HasSubstr((dir_ / "none.gz").string() + ": cannot be read"));
}

TEST_F(GzipFile, RecordedEpisodesReplaceAnOlderPlainCopy) {
  write_file_atomically(dir_ / kPlainEpisodesFile, "old\n");
  EXPECT_EQ(episodes_file_of(dir_), dir_ / kPlainEpisodesFile);
  write_recorded_episodes(dir_, lines(4));
  EXPECT_FALSE(fs::exists(dir_ / kPlainEpisodesFile));
  EXPECT_EQ(episodes_file_of(dir_), dir_ / kEpisodesFile);
  EXPECT_EQ(read_gzip_file(dir_ / kEpisodesFile), lines(4));
}

}  // namespace
}  // namespace gambench::host
