// A rollout against its reference from above (`dart eval CLIP --picture PNG`): the box's path in
// the reference (blue) and in physics (orange), the pelvis paths (thin), the requested goal (a
// black ring) and the goal reached in physics (an orange dot joined to it), the box's start (a
// square) and, when the rollout fell, a red cross where it fell. World x right, y up, one scale.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <string>

#include "dart/motion/clip.h"
#include "dart/tasks/task.h"

namespace dart::render {

struct EvalFigure {
  const motion::Clip* reference = nullptr;
  const motion::Clip* rollout = nullptr;
  // Task axes order. The requested goal: the clip's metadata goal, or what the reference
  // achieves; the reached one: the task metric on the rollout (empty: not drawn).
  std::optional<Eigen::VectorXd> requested_goal;
  Eigen::VectorXd reached_goal;
  bool fell = false;
  std::string title;
};

// Where a world point (x, y) lands in the picture (for tests).
struct FigureFrame {
  double centre_x = 0, centre_y = 0, metres_per_px = 1;
  int left = 0, top = 0, size = 0;
  Eigen::Vector2i Pixel(const Eigen::Vector2d& world) const;
};

// A planar goal in the world (tasks::PlanarGoal: push and kick as given, pick-and-place from the
// clip's box start and start heading); nullopt for a goal that is not planar (the hand-off).
std::optional<Eigen::Vector2d> GoalInWorld(const tasks::Task& task, const Eigen::VectorXd& goal,
                                           const motion::Clip& clip);

// Writes the PNG; throws dart::Error when a clip is missing, has no frames, or the file cannot be
// written.
FigureFrame WriteEvalFigure(const EvalFigure& figure, const tasks::Task& task,
                            const std::filesystem::path& path);

}  // namespace dart::render
