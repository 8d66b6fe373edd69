// Animated GIF files (GIF89a), written and read here because OpenCV 4.6 has no GIF codec.
// The writer maps colours onto a fixed 6x7x6 colour cube (252 entries, one global colour table)
// and LZW-compresses each frame; the reader decodes any GIF89a/87a (global or local tables,
// interlaced or not) into full-canvas BGR frames.
#pragma once

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <vector>

namespace dart::render {

class GifWriter {
 public:
  // Opens `path` for a width x height animation that loops forever; each frame is shown for
  // `delay_cs` hundredths of a second. Throws dart::Error when the file cannot be created.
  GifWriter(const std::filesystem::path& path, int width, int height, int delay_cs);
  ~GifWriter();
  GifWriter(const GifWriter&) = delete;
  GifWriter& operator=(const GifWriter&) = delete;

  // Appends one BGR (CV_8UC3) frame of the size given at construction.
  void AddFrame(const cv::Mat& bgr);
  // Writes the trailer and closes the file (the destructor does it too).
  void Close();
  int frames() const { return frames_; }

 private:
  std::filesystem::path path_;
  std::ofstream out_;
  int width_;
  int height_;
  int delay_cs_;
  int frames_ = 0;
  bool closed_ = false;
};

struct GifAnimation {
  int width = 0;
  int height = 0;
  std::vector<cv::Mat> frames;  // BGR, canvas size, after compositing each image
  std::vector<int> delays_cs;   // one per frame, from the graphic control extensions
};

// Reads every frame of a GIF. Throws dart::Error naming the file when it is not a valid GIF.
GifAnimation ReadGif(const std::filesystem::path& path);

// The palette index the writer gives a BGR colour (exposed for tests).
uint8_t GifPaletteIndex(uint8_t b, uint8_t g, uint8_t r);

}  // namespace dart::render
