// Settings of the fitness function: the kernel widths (sigma) of the paper's terms and the
// choices of frame, time aggregation and contact scoring. Read from YAML
// (configs/fitness/default.yaml; docs/fitness.md lists every key).
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dart/core/config.h"

namespace dart::fitness {

// How a per-frame squared error e_t^2 becomes a term in [0, 1].
enum class TimeAggregation {
  kMeanOfKernels,  // R = mean_t exp(-e_t^2 / sigma^2): the mean per-step tracking reward
  kKernelOfMean,   // R = exp(-(mean_t e_t^2) / sigma^2): stricter (Jensen: never larger)
};

// Where key-body positions are compared.
enum class BodyFrame {
  kRoot,   // in the pelvis (root) frame: R^T (p_body - p_root); posture only
  kWorld,  // world positions as they are
};

// How R_contact counts expected contacts.
enum class ContactMode {
  kAllPerFrame,  // fraction of frames with an expected contact at which all of them are made
  kPerContact,   // fraction of expected (frame, contact) pairs that are made
};

// When body poses and velocities are (re)computed by forward kinematics.
enum class ForwardKinematicsMode {
  kMissing,  // only when a clip lacks body arrays, a key body or body velocities
  kAlways,   // always, on both clips, with the robot model (consistent body definitions)
};

struct FitnessOptions {
  // Kernel widths, paper defaults (Humanoid-DART, Physics-Based Motion Evaluator).
  double sigma_key_body_pos = 0.05;  // m
  double sigma_link_vel = 1.0;       // m/s
  double sigma_root_pos = 0.05;      // m
  double sigma_root_ori = 0.4;       // rad
  double sigma_leg_joints = 0.04;    // rad
  double sigma_object_pose = 1.0;    // 6-DoF pose error units, see object_orientation_weight

  // Fitness threshold of the elite archive (paper: tau_f; the paper gives no value), and
  // per-task overrides (YAML `tau_f_tasks: {push: ...}`): docs/archive.md shows what each admits.
  double tau_f = 0.001;
  std::map<std::string, double> tau_f_tasks;
  // The threshold of a task: its override, else tau_f.
  double TauF(const std::string& task) const;

  // Object pose error e^2 = |dp|^2 + object_orientation_weight * angle^2 (m^2 per rad^2).
  double object_orientation_weight = 1.0;

  TimeAggregation time_aggregation = TimeAggregation::kMeanOfKernels;
  BodyFrame key_body_frame = BodyFrame::kRoot;
  ContactMode contact_mode = ContactMode::kAllPerFrame;
  // A rollout contact flag counts as made when > contact_threshold; a mask entry as expected
  // when > contact_threshold.
  double contact_threshold = 0.5;
  // An expected contact counts as made when the rollout makes it within this many frames of the
  // expected one (a kick's toe is on the box for one or two control steps, and the reference's
  // proximity rule is no more exact than that).
  int contact_slack_frames = 1;
  ForwardKinematicsMode forward_kinematics = ForwardKinematicsMode::kMissing;

  // Bodies for R_pos and R_vel; empty = dart::robot::TrackedBodyNames() (the 14 of BeyondMimic).
  std::vector<std::string> key_bodies;

  // The key bodies in use (key_bodies or the default 14).
  std::vector<std::string> KeyBodies() const;

  // Reads the keys of `cfg` (a file's top level or a section of a larger file); every key is
  // optional and defaults to the values above. The caller runs CheckNoUnknownKeys().
  static FitnessOptions FromConfig(const Config& cfg);
  // Loads a YAML file (e.g. dart::ConfigPath("fitness/default.yaml")) and rejects unknown keys.
  static FitnessOptions Load(const std::string& path);
};

const char* ToString(TimeAggregation v);
const char* ToString(BodyFrame v);
const char* ToString(ContactMode v);
const char* ToString(ForwardKinematicsMode v);
// Inverses of ToString; throw dart::Error naming the valid choices.
TimeAggregation TimeAggregationFromString(const std::string& s);
ContactMode ContactModeFromString(const std::string& s);

}  // namespace dart::fitness
