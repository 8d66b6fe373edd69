// The GIF encoder against our decoder: exact palette indices survive LZW, including the table
// resets a large noisy image forces, and the file has the blocks a viewer expects.
#include "dart/render/gif_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "dart/core/error.h"

namespace dart::render {
namespace {

std::filesystem::path TempPath(const std::string& name) {
  const auto dir = std::filesystem::path(DART_BINARY_DIR) / "render_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

TEST(GifFile, NoiseRoundTripsThroughPalette) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255);
  std::vector<cv::Mat> frames;
  for (int f = 0; f < 3; ++f) {
    cv::Mat img(311, 257, CV_8UC3);  // odd sizes; ~80k noisy pixels per frame force LZW resets
    for (int y = 0; y < img.rows; ++y) {
      for (int x = 0; x < img.cols; ++x) {
        img.at<cv::Vec3b>(y, x) =
            cv::Vec3b(static_cast<uint8_t>(byte(rng)), static_cast<uint8_t>(byte(rng)),
                      static_cast<uint8_t>(byte(rng)));
      }
    }
    frames.push_back(img);
  }
  const auto path = TempPath("noise.gif");
  {
    GifWriter writer(path, 257, 311, 7);
    for (const cv::Mat& f : frames) writer.AddFrame(f);
    EXPECT_EQ(writer.frames(), 3);
  }
  const GifAnimation gif = ReadGif(path);
  ASSERT_EQ(gif.frames.size(), 3u);
  EXPECT_EQ(gif.width, 257);
  EXPECT_EQ(gif.height, 311);
  EXPECT_EQ(gif.delays_cs, std::vector<int>({7, 7, 7}));
  // Decoding each pixel and quantizing the original must give the same palette colour.
  for (size_t f = 0; f < 3; ++f) {
    int mismatches = 0;
    for (int y = 0; y < 311; ++y) {
      for (int x = 0; x < 257; ++x) {
        const cv::Vec3b o = frames[f].at<cv::Vec3b>(y, x);
        const cv::Vec3b d = gif.frames[f].at<cv::Vec3b>(y, x);
        if (GifPaletteIndex(o[0], o[1], o[2]) != GifPaletteIndex(d[0], d[1], d[2])) ++mismatches;
        // Quantization error is at most half a level step (25.5 for 6 levels).
        for (int c = 0; c < 3; ++c) ASSERT_LE(std::abs(o[c] - d[c]), 26);
      }
    }
    EXPECT_EQ(mismatches, 0) << "frame " << f;
  }
}

TEST(GifFile, FlatImageCompressesWell) {
  const auto path = TempPath("flat.gif");
  {
    GifWriter writer(path, 400, 300, 10);
    writer.AddFrame(cv::Mat(300, 400, CV_8UC3, cv::Scalar(255, 0, 0)));
  }
  EXPECT_LT(std::filesystem::file_size(path), 3000u);
  const GifAnimation gif = ReadGif(path);
  ASSERT_EQ(gif.frames.size(), 1u);
  EXPECT_EQ(gif.frames[0].at<cv::Vec3b>(150, 200), cv::Vec3b(255, 0, 0));
  EXPECT_EQ(gif.frames[0].at<cv::Vec3b>(299, 399), cv::Vec3b(255, 0, 0));
}

TEST(GifFile, WrongFrameSizeAndNonGifAreErrors) {
  const auto path = TempPath("wrong.gif");
  GifWriter writer(path, 40, 30, 10);
  EXPECT_THROW(writer.AddFrame(cv::Mat(31, 40, CV_8UC3)), dart::Error);
  writer.Close();
  const auto text = TempPath("not_a.gif");
  std::ofstream(text) << "hello, not a gif";
  EXPECT_THROW(ReadGif(text), dart::Error);
  EXPECT_THROW(ReadGif(TempPath("missing.gif")), dart::Error);
}

}  // namespace
}  // namespace dart::render
