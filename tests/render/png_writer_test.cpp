#include "render/png_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

namespace turnlab::render {
namespace {

namespace fs = std::filesystem;

Image Gradient(int w, int h) {
  Image im{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h * 4)};
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = im.rgba.data() + (static_cast<std::size_t>(y) * w + x) * 4;
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y * 11);
      p[2] = static_cast<std::uint8_t>(x ^ y);
      p[3] = static_cast<std::uint8_t>(255 - x);
    }
  }
  return im;
}

TEST(Png, RoundTripKeepsEveryPixelAndRowZeroIsTheTop) {
  const fs::path dir = fs::path(TURNLAB_BINARY_DIR) / "test-out/render/png";
  fs::remove_all(dir);
  const Image im = Gradient(37, 21);
  WritePng(dir / "sub/g.png", im, 9);  // creates the missing folders
  const Image back = ReadPng(dir / "sub/g.png");
  EXPECT_TRUE(back == im);
  EXPECT_EQ(back.At(3, 0)[0], 21);  // x = 3 -> 21 in red, first row
  // no temporary file is left beside it
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(Png, UnwritablePathIsNamedInTheError) {
  const fs::path dir = fs::path(TURNLAB_BINARY_DIR) / "test-out/render/png_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  WritePng(dir / "file", Gradient(4, 4));
  try {
    WritePng(dir / "file/inside.png", Gradient(4, 4));  // parent is a regular file
    FAIL() << "wrote below a regular file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("file/inside.png"), std::string::npos) << e.what();
  }
}

TEST(Png, InconsistentImageIsRejected) {
  Image im = Gradient(4, 4);
  im.rgba.pop_back();
  EXPECT_THROW(WritePng("/tmp/never.png", im), std::invalid_argument);
  EXPECT_THROW(ReadPng("/nonexistent/x.png"), std::runtime_error);
}

}  // namespace
}  // namespace turnlab::render
