// `dart render`: a clip (and optionally a rollout beside it) to a still or a video, chosen by
// the output's extension: .png (one frame, or a contact sheet of evenly spaced frames), .mp4
// (OpenCV VideoWriter through FFmpeg) or .gif (our own GIF89a encoder). docs/render.md.
#pragma once

#include <filesystem>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dart/render/clip_renderer.h"

namespace dart::render {

struct RenderOptions {
  int width = 0;         // width of one frame (all panels) in px; 0 = 400 px per view, GIF 240
  double fps = 0.0;      // video frame rate; 0 = the clip's for .mp4, min(clip's, 15) for .gif
  int frame = -1;        // .png: this frame of the first clip; -1 = a contact sheet
  int sheet_frames = 6;  // .png contact sheet: this many frames, first to last
  bool progress = true;  // progress bar on stderr for videos
};

struct RenderResult {
  int frames = 0;       // frames written (PNG: frames on the sheet)
  cv::Size frame_size;  // one frame
  cv::Size file_size;   // the image or video size
  double fps = 0.0;     // videos: the frame rate written
  std::string codec;    // .mp4: the fourcc that worked
};

// Renders `panels` into `out`. Throws dart::Error for an unknown extension, a bad option, a clip
// that does not fit the model, or an output that cannot be written.
RenderResult RenderToFile(const robot::RobotModel& model, std::vector<RenderPanel> panels,
                          const std::filesystem::path& out, const RenderOptions& options);

}  // namespace dart::render
