// Draws a clip (and optionally a rollout beside it) as pictures of the robot's collision geoms,
// posed by MuJoCo forward kinematics of the robot model, with OpenCV only (headless, no GL).
//
// One panel per clip, panels side by side (reference left, rollout right). Each panel holds two
// orthographic views of the same instant: "side" (from the robot's right, its front to the
// right of the picture) and "front" (facing the robot), both tilted 20 degrees down so the floor
// grid reads as a floor. "Front" is fixed per render: the first clip's mean root heading, so all
// panels are seen from the same direction and the views do not spin when the robot turns. Each
// panel's camera follows its own root in x-y, smoothed by a centred one-second moving average, so
// the robot stays centred and the grid shows the motion. Primitives are painted back to front
// (painter's algorithm) and shaded by depth; the robot's left side is blue, its right side orange,
// the trunk grey, the box brown; shadows are the geoms dropped straight onto the floor.
#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "dart/motion/clip.h"
#include "dart/robot/robot_model.h"

namespace dart::render {

// Colours (BGR) before shading; tests look for them.
inline const cv::Scalar kLeftColour{200, 120, 40};    // blue
inline const cv::Scalar kRightColour{40, 130, 230};   // orange
inline const cv::Scalar kTrunkColour{165, 165, 165};  // grey
inline const cv::Scalar kBoxColour{60, 110, 170};     // brown
inline const cv::Scalar kBackground{245, 240, 235};
inline const cv::Scalar kFloorColour{215, 215, 210};

// The default box when the clip's metadata has no "object_size" (full edge lengths, m).
inline constexpr double kDefaultBoxSize[3] = {0.32, 0.30, 0.30};

struct RenderPanel {
  const motion::Clip* clip = nullptr;
  std::string label;  // "reference", "rollout", or the file name
};

class ClipRenderer {
 public:
  // `view_width` is the width of one view in pixels (a view is square). Checks each clip's joint
  // count against the model and throws dart::Error naming the panel when it does not match.
  ClipRenderer(const robot::RobotModel& model, std::vector<RenderPanel> panels, int view_width);

  // The picture at time t (s) from the first clip's start; each clip holds its last frame
  // after its end. Not thread-safe: one mjData is reused for posing.
  cv::Mat Render(double time) const;

  cv::Size size() const {
    return {view_width_ * 2 * static_cast<int>(panels_.size()), view_width_};
  }
  // The longest clip's duration (s) and the first clip's frame rate.
  double duration() const;
  double fps() const { return panels_.front().clip->fps; }

 private:
  struct Primitive;
  void PoseModel(const motion::Clip& clip, int frame) const;
  std::vector<Primitive> CollectPrimitives(const motion::Clip& clip, int frame) const;
  void DrawView(cv::Mat& view, const std::vector<Primitive>& prims, const cv::Vec3d& target,
                double azimuth) const;

  const robot::RobotModel& model_;
  robot::DataPtr data_;
  std::vector<RenderPanel> panels_;
  std::vector<std::vector<cv::Vec3d>> camera_targets_;  // per panel, per frame
  std::vector<cv::Scalar> geom_colours_;                // per geom; alpha 0 = not drawn
  std::vector<cv::Vec3d> box_sizes_;                    // per panel, full edge lengths
  double heading_ = 0.0;                                // rad, the first clip's mean yaw
  int view_width_;
};

}  // namespace dart::render
