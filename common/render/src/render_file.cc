#include "dart/render/render_file.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "dart/core/error.h"
#include "dart/core/progress.h"
#include "dart/render/gif_file.h"

namespace dart::render {
namespace {

enum class Format { kPng, kMp4, kGif };

Format FormatOf(const std::filesystem::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".png") return Format::kPng;
  if (ext == ".mp4") return Format::kMp4;
  if (ext == ".gif") return Format::kGif;
  Fail("{}: unknown output extension '{}' (expected .png, .mp4 or .gif)", out.string(), ext);
}

int ViewWidth(const RenderOptions& options, Format format, size_t panels) {
  const int per_frame = static_cast<int>(2 * panels);
  int view = options.width > 0 ? options.width / per_frame : (format == Format::kGif ? 240 : 400);
  view -= view % 2;  // video encoders want even sizes
  if (view < 64) {
    Fail("render: --width {} leaves {} px per view; at least {} px are needed for {} views",
         options.width, view, 64 * per_frame, per_frame);
  }
  return view;
}

RenderResult WritePng(const ClipRenderer& renderer, const std::filesystem::path& out,
                      const RenderOptions& options, size_t panels) {
  RenderResult result;
  result.frame_size = renderer.size();
  cv::Mat image;
  if (options.frame >= 0) {
    image = renderer.Render(options.frame / renderer.fps());
    result.frames = 1;
  } else {
    const int n = std::max(1, options.sheet_frames);
    const int cols = panels == 1 ? 2 : 1;
    const int rows = (n + cols - 1) / cols;
    const cv::Size fs = renderer.size();
    image = cv::Mat(rows * fs.height, cols * fs.width, CV_8UC3, cv::Scalar(255, 255, 255));
    for (int k = 0; k < n; ++k) {
      const double t = n == 1 ? 0.0 : renderer.duration() * k / (n - 1);
      renderer.Render(t).copyTo(
          image(cv::Rect((k % cols) * fs.width, (k / cols) * fs.height, fs.width, fs.height)));
    }
    // White rules between the tiles.
    for (int c = 1; c < cols; ++c) {
      cv::line(image, {c * fs.width, 0}, {c * fs.width, image.rows}, cv::Scalar(255, 255, 255), 3);
    }
    for (int r = 1; r < rows; ++r) {
      cv::line(image, {0, r * fs.height}, {image.cols, r * fs.height}, cv::Scalar(255, 255, 255),
               3);
    }
    result.frames = n;
  }
  if (!cv::imwrite(out.string(), image)) Fail("{}: cannot write the PNG", out.string());
  result.file_size = image.size();
  return result;
}

RenderResult WriteMp4(const ClipRenderer& renderer, const std::filesystem::path& out,
                      const RenderOptions& options) {
  RenderResult result;
  result.fps = options.fps > 0 ? options.fps : renderer.fps();
  result.frame_size = result.file_size = renderer.size();
  cv::VideoWriter writer;
  // H.264 (avc1, via libx264 in Debian's FFmpeg) plays in browsers and is ~5x smaller than
  // MPEG-4 part 2 (mp4v), the fallback when no H.264 encoder is present.
  for (const char* fourcc : {"avc1", "mp4v"}) {
    if (writer.open(out.string(), cv::CAP_FFMPEG,
                    cv::VideoWriter::fourcc(fourcc[0], fourcc[1], fourcc[2], fourcc[3]), result.fps,
                    renderer.size())) {
      result.codec = fourcc;
      break;
    }
  }
  if (!writer.isOpened()) {
    Fail(
        "{}: OpenCV's FFmpeg backend cannot write MP4 here (tried fourcc mp4v and avc1); "
        "render a .gif or .png instead",
        out.string());
  }
  const int n = static_cast<int>(std::floor(renderer.duration() * result.fps + 1e-9)) + 1;
  Progress progress("render " + out.filename().string(), n, options.progress);
  for (int k = 0; k < n; ++k) {
    writer.write(renderer.Render(k / result.fps));
    progress.Tick();
  }
  progress.Done();
  writer.release();
  result.frames = n;
  return result;
}

RenderResult WriteGif(const ClipRenderer& renderer, const std::filesystem::path& out,
                      const RenderOptions& options) {
  RenderResult result;
  const double wanted = options.fps > 0 ? options.fps : std::min(renderer.fps(), 15.0);
  // GIF delays are whole hundredths of a second, and viewers clamp delays under 2.
  const int delay_cs = std::max(2, static_cast<int>(std::lround(100.0 / wanted)));
  result.fps = 100.0 / delay_cs;
  result.frame_size = result.file_size = renderer.size();
  const int n = static_cast<int>(std::floor(renderer.duration() * result.fps + 1e-9)) + 1;
  GifWriter gif(out, renderer.size().width, renderer.size().height, delay_cs);
  Progress progress("render " + out.filename().string(), n, options.progress);
  for (int k = 0; k < n; ++k) {
    gif.AddFrame(renderer.Render(k / result.fps));
    progress.Tick();
  }
  progress.Done();
  gif.Close();
  result.frames = n;
  return result;
}

}  // namespace

RenderResult RenderToFile(const robot::RobotModel& model, std::vector<RenderPanel> panels,
                          const std::filesystem::path& out, const RenderOptions& options) {
  const Format format = FormatOf(out);
  if (options.fps < 0 || !std::isfinite(options.fps)) Fail("render: --fps must be positive");
  if (options.fps > 240) Fail("render: --fps {} is above 240", options.fps);
  if (panels.empty()) Fail("render: nothing to draw (no clip)");
  if (options.frame >= 0 && options.frame >= panels.front().clip->frames()) {
    Fail("{}: --frame {} is past the last frame {}", panels.front().label, options.frame,
         panels.front().clip->frames() - 1);
  }
  const size_t count = panels.size();
  const ClipRenderer renderer(model, std::move(panels), ViewWidth(options, format, count));
  if (!out.parent_path().empty() && !std::filesystem::is_directory(out.parent_path())) {
    Fail("{}: the folder {} does not exist", out.string(), out.parent_path().string());
  }
  switch (format) {
    case Format::kPng:
      return WritePng(renderer, out, options, count);
    case Format::kMp4:
      return WriteMp4(renderer, out, options);
    case Format::kGif:
      return WriteGif(renderer, out, options);
  }
  Fail("render: unreachable");
}

}  // namespace dart::render
