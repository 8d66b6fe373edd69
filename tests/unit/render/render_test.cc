// Renders the shared OMOMO demo with the real G1 model and checks the pictures and files.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "dart/core/error.h"
#include "dart/motion/clip_io.h"
#include "dart/render/gif_file.h"
#include "dart/render/render_file.h"
#include "dart/test_support/shared_data.h"
#include "dart/test_support/skip.h"

namespace dart::render {
namespace {

const std::filesystem::path kDemo = test_support::DemoNpz();

std::filesystem::path TempPath(const std::string& name) {
  const auto dir = std::filesystem::path(DART_BINARY_DIR) / "render_test";
  std::filesystem::create_directories(dir);
  return dir / name;
}

class RenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    model_ = new robot::RobotModel(robot::RobotModel::Load());
    demo_ = new motion::Clip(motion::ReadClip(kDemo));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete demo_;
  }
  static std::vector<RenderPanel> Demo() { return {{demo_, "reference"}}; }
  static robot::RobotModel* model_;
  static motion::Clip* demo_;
};
robot::RobotModel* RenderTest::model_ = nullptr;
motion::Clip* RenderTest::demo_ = nullptr;

// Robot pixels: the blue left side or the orange right side (the floor and sky are grey, the
// box brown with B < R but far less saturated than the orange).
cv::Mat RobotMask(const cv::Mat& img, bool blue_only = false) {
  cv::Mat mask(img.size(), CV_8U, cv::Scalar(0));
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      const int b = p[0], g = p[1], r = p[2];
      const bool blue = b > r + 70 && b > g + 30;
      const bool orange = r > b + 110 && r > g + 40;
      if (blue || (!blue_only && orange)) mask.at<uint8_t>(y, x) = 255;
    }
  }
  return mask;
}

int BrownPixels(const cv::Mat& img) {
  int brown = 0;
  for (int y = 0; y < img.rows; ++y) {
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[2] > p[0] + 50 && p[2] < p[0] + 140 && p[1] > p[0] + 20 && p[2] > p[1] + 20) ++brown;
    }
  }
  return brown;
}

TEST_F(RenderTest, PngFrameShowsTheRobotInBothViews) {
  const auto path = TempPath("frame0.png");
  RenderOptions options;
  options.frame = 0;
  const RenderResult result = RenderToFile(*model_, Demo(), path, options);
  EXPECT_EQ(result.frames, 1);
  const cv::Mat img = cv::imread(path.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 400);
  // Both the left-side (blue) and right-side (orange) limbs show in each view.
  for (int v = 0; v < 2; ++v) {
    const cv::Mat view = img(cv::Rect(v * 400, 0, 400, 400));
    const int blue = cv::countNonZero(RobotMask(view, true));
    const int any = cv::countNonZero(RobotMask(view));
    EXPECT_GT(blue, 300) << "view " << v;
    EXPECT_GT(any - blue, 300) << "view " << v;
    EXPECT_LT(any, 400 * 400 / 3) << "view " << v;  // not flooded either
  }
  // The box is drawn: brown pixels present.
  EXPECT_GT(BrownPixels(img), 500);
}

TEST_F(RenderTest, BoxSizeComesFromMetadata) {
  RenderOptions options;
  options.frame = 0;
  RenderToFile(*model_, Demo(), TempPath("box_default.png"), options);
  motion::Clip big = *demo_;
  big.metadata["object_size"] = "0.5 0.5 0.5";
  RenderToFile(*model_, {{&big, "big"}}, TempPath("box_big.png"), options);
  const int default_box = BrownPixels(cv::imread(TempPath("box_default.png").string()));
  const int big_box = BrownPixels(cv::imread(TempPath("box_big.png").string()));
  // Projected area grows with the square of the size: (0.5 / 0.3)^2 = 2.8, less occlusion.
  EXPECT_GT(big_box, 1.8 * default_box);
}

TEST_F(RenderTest, RobotPixelsChangeBetweenFarFrames) {
  RenderOptions options;
  options.frame = 0;
  RenderToFile(*model_, Demo(), TempPath("first.png"), options);
  options.frame = demo_->frames() / 2;
  RenderToFile(*model_, Demo(), TempPath("middle.png"), options);
  const cv::Mat a = RobotMask(cv::imread(TempPath("first.png").string()));
  const cv::Mat b = RobotMask(cv::imread(TempPath("middle.png").string()));
  cv::Mat both, either;
  cv::bitwise_and(a, b, both);
  cv::bitwise_or(a, b, either);
  const double overlap = cv::countNonZero(both) / static_cast<double>(cv::countNonZero(either));
  EXPECT_LT(overlap, 0.8) << "the pose should differ between frame 0 and frame "
                          << demo_->frames() / 2;
  EXPECT_GT(cv::countNonZero(either), 1000);
}

TEST_F(RenderTest, ContactSheetTilesEvenlySpacedFrames) {
  const auto path = TempPath("sheet.png");
  RenderOptions options;
  options.width = 600;
  options.sheet_frames = 5;
  const RenderResult result = RenderToFile(*model_, Demo(), path, options);
  EXPECT_EQ(result.frames, 5);
  const cv::Mat img = cv::imread(path.string());
  EXPECT_EQ(img.cols, 2 * 600);
  EXPECT_EQ(img.rows, 3 * 300);
  // Every tile holds a robot; the unused sixth tile is blank.
  for (int k = 0; k < 6; ++k) {
    const cv::Mat tile = img(cv::Rect((k % 2) * 600, (k / 2) * 300, 600, 300));
    const int robot = cv::countNonZero(RobotMask(tile));
    if (k < 5) {
      EXPECT_GT(robot, 300) << "tile " << k;
    } else {
      EXPECT_EQ(robot, 0);
    }
  }
}

TEST_F(RenderTest, RolloutPanelSitsBesideTheReference) {
  const motion::Clip rollout = motion::SliceFrames(*demo_, 30, demo_->frames());
  const auto path = TempPath("compare.png");
  RenderOptions options;
  options.frame = 0;
  RenderToFile(*model_, {{demo_, "reference"}, {&rollout, "rollout"}}, path, options);
  const cv::Mat img = cv::imread(path.string());
  EXPECT_EQ(img.cols, 1600);
  EXPECT_EQ(img.rows, 400);
  for (int v = 0; v < 4; ++v) {
    EXPECT_GT(cv::countNonZero(RobotMask(img(cv::Rect(v * 400, 0, 400, 400)))), 500) << v;
  }
  // Different poses at the same time: the two panels differ.
  cv::Mat diff;
  cv::absdiff(RobotMask(img(cv::Rect(0, 0, 800, 400))), RobotMask(img(cv::Rect(800, 0, 800, 400))),
              diff);
  EXPECT_GT(cv::countNonZero(diff), 500);
}

TEST_F(RenderTest, NonFiniteRolloutFramesAreSkippedNotCrashed) {
  motion::Clip broken = *demo_;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int t = 100; t < broken.frames(); ++t) {
    broken.root_pos.row(t).setConstant(nan);
    broken.joint_pos.row(t).setConstant(nan);
    broken.object_pos.row(t).setConstant(nan);
  }
  const ClipRenderer renderer(*model_, {{demo_, "reference"}, {&broken, "rollout"}}, 200);
  const cv::Mat late = renderer.Render(200 / demo_->fps);
  EXPECT_GT(cv::countNonZero(RobotMask(late(cv::Rect(0, 0, 400, 200)))), 200);  // reference
  EXPECT_EQ(cv::countNonZero(RobotMask(late(cv::Rect(400, 0, 400, 200)))), 0);  // nothing drawn
  const cv::Mat early = renderer.Render(50 / demo_->fps);
  EXPECT_GT(cv::countNonZero(RobotMask(early(cv::Rect(400, 0, 400, 200)))), 200);
}

// Walks the GIF blocks on its own (independent of ReadGif) and counts image descriptors.
int CountGifImages(const std::filesystem::path& path, std::string* signature) {
  std::ifstream in(path, std::ios::binary);
  std::vector<uint8_t> d((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (d.size() < 13) return -1;
  *signature = std::string(d.begin(), d.begin() + 6);
  size_t p = 13;
  if (d[10] & 0x80) p += 3u * (2u << (d[10] & 7));
  auto skip_sub_blocks = [&] {
    while (p < d.size() && d[p] != 0) p += d[p] + 1u;
    ++p;
  };
  int images = 0;
  while (p < d.size()) {
    const uint8_t block = d[p++];
    if (block == 0x3B) return images;
    if (block == 0x21) {
      ++p;  // label
      skip_sub_blocks();
    } else if (block == 0x2C) {
      const uint8_t flags = d[p + 8];
      p += 9;
      if (flags & 0x80) p += 3u * (2u << (flags & 7));
      ++p;  // LZW minimum code size
      skip_sub_blocks();
      ++images;
    } else {
      return -2;
    }
  }
  return -3;  // no trailer
}

TEST_F(RenderTest, GifHasOneImagePerFrameAndDecodes) {
  const motion::Clip clip = motion::SliceFrames(*demo_, 0, static_cast<int>(2 * demo_->fps) + 1);
  const auto path = TempPath("demo.gif");
  RenderOptions options;
  options.fps = 10;
  options.progress = false;
  const RenderResult result = RenderToFile(*model_, {{&clip, "reference"}}, path, options);
  EXPECT_EQ(result.frames, 21);  // 2 s at 10 fps, both ends
  EXPECT_DOUBLE_EQ(result.fps, 10.0);
  EXPECT_EQ(result.frame_size, cv::Size(480, 240));
  std::string signature;
  EXPECT_EQ(CountGifImages(path, &signature), 21);
  EXPECT_EQ(signature, "GIF89a");
  const GifAnimation gif = ReadGif(path);
  ASSERT_EQ(gif.frames.size(), 21u);
  EXPECT_EQ(gif.delays_cs.front(), 10);
  EXPECT_EQ(gif.frames[0].size(), cv::Size(480, 240));
  // Decoded first frame = the rendered first frame, up to palette quantization.
  const ClipRenderer renderer(*model_, {{&clip, "reference"}}, 240);
  cv::Mat diff;
  cv::absdiff(renderer.Render(0.0), gif.frames[0], diff);
  const cv::Scalar mean = cv::mean(diff);
  EXPECT_LT(mean[0] + mean[1] + mean[2], 3 * 14.0);
  EXPECT_GT(cv::countNonZero(RobotMask(gif.frames[0](cv::Rect(0, 0, 240, 240)))), 50);
  EXPECT_GT(cv::countNonZero(RobotMask(gif.frames[0](cv::Rect(240, 0, 240, 240)))), 50);
}

TEST_F(RenderTest, Mp4ReadsBackWithTheFrameCount) {
  const motion::Clip clip = motion::SliceFrames(*demo_, 0, static_cast<int>(demo_->fps) + 1);
  const auto path = TempPath("demo.mp4");
  std::filesystem::remove(path);
  RenderOptions options;
  options.fps = 20;
  options.width = 480;
  options.progress = false;
  RenderResult result;
  try {
    result = RenderToFile(*model_, {{&clip, "reference"}}, path, options);
  } catch (const dart::Error& e) {
    if (std::strstr(e.what(), "cannot write MP4")) DART_SKIP(e.what());
    throw;
  }
  EXPECT_EQ(result.frames, 21);
  cv::VideoCapture capture(path.string());
  ASSERT_TRUE(capture.isOpened()) << path;
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH)), 480);
  EXPECT_EQ(static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT)), 240);
  int frames = 0;
  cv::Mat frame, first;
  while (capture.read(frame)) {
    if (frames == 0) first = frame.clone();
    ++frames;
  }
  EXPECT_EQ(frames, 21);
  ASSERT_FALSE(first.empty());
  EXPECT_GT(cv::countNonZero(RobotMask(first)), 100);
}

TEST_F(RenderTest, BadInputsAreErrors) {
  const auto avi = TempPath("out.avi");
  std::filesystem::remove(avi);
  try {
    RenderToFile(*model_, Demo(), avi, {});
    FAIL() << "expected dart::Error";
  } catch (const dart::Error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown output extension '.avi'"), std::string::npos)
        << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(avi));
  // A clip with 28 joints does not fit the G1 model.
  motion::Clip short_clip = *demo_;
  short_clip.joint_pos = demo_->joint_pos.leftCols(28);
  try {
    RenderToFile(*model_, {{&short_clip, "short.npz"}}, TempPath("short.png"), {});
    FAIL() << "expected dart::Error";
  } catch (const dart::Error& e) {
    EXPECT_NE(std::string(e.what()).find("short.npz: the clip has 28 joint columns"),
              std::string::npos)
        << e.what();
  }
  RenderOptions past_end;
  past_end.frame = demo_->frames();
  EXPECT_THROW(RenderToFile(*model_, Demo(), TempPath("past.png"), past_end), dart::Error);
  RenderOptions narrow;
  narrow.width = 100;
  EXPECT_THROW(RenderToFile(*model_, Demo(), TempPath("narrow.png"), narrow), dart::Error);
  EXPECT_THROW(RenderToFile(*model_, Demo(), TempPath("no/such/dir/x.png"), {}), dart::Error);
  EXPECT_THROW(motion::ReadClip(TempPath("missing.npz")), dart::Error);
}

}  // namespace
}  // namespace dart::render
