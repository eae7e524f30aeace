#include "files/png_file.hpp"

#include <filesystem>
#include <fstream>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include "../../support/expect_throws_message.hpp"

namespace gambench::host {
namespace {

using ::testing::HasSubstr;

TEST(PngFile, PngHasTheImageSize) {
  Image image;
  image.width = 5;
  image.height = 3;
  image.rgb.assign(45, 128);
  const auto path = std::filesystem::temp_directory_path() / "gambench_renderer_test.png";
  write_png(path, image);
  std::ifstream in(path, std::ios::binary);
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(std::string(bytes.begin() + 1, bytes.begin() + 4), "PNG");
  EXPECT_EQ(bytes[19], 5);  // IHDR width (big-endian)
  EXPECT_EQ(bytes[23], 3);  // IHDR height
  std::filesystem::remove(path);
}

TEST(PngFile, WrongSizedImageIsRefusedNamingTheFile) {
  Image image;
  image.width = 4;
  image.height = 4;
  GAMBENCH_EXPECT_THROWS_MESSAGE(write_png("/tmp/x.png", image), std::invalid_argument, HasSubstr("/tmp/x.png"));
}

}  // namespace
}  // namespace gambench::host
