// What the fitness function reports: the gated product, every term with its raw aggregated
// error, the contact counts, the frames used and the gate. Serialises to and from JSON in the
// layout of docs/fitness.md.
#pragma once

#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

namespace dart::fitness {

// One Gaussian term R = kernel(e_t^2 / sigma^2) aggregated over the frames used.
struct KernelTerm {
  double value = 1.0;          // the term, in [0, 1]
  double sigma = 0.0;          // kernel width used
  double mean_sq_error = 0.0;  // mean over frames of e_t^2 (e_t^2 itself a mean over items)
  double rms_error = 0.0;      // sqrt(mean_sq_error), in the term's unit
  double max_error = 0.0;      // max over frames of e_t
  bool applicable = true;      // false: nothing to compare (no object): value 1, errors 0
};

// Contact counts of one expected contact name over the frames used.
struct ContactCount {
  std::string name;
  int expected_frames = 0;  // frames at which it was expected
  int made_frames = 0;      // of those, frames at which the rollout made it
};

// The contact indicator term.
struct ContactTerm {
  double value = 1.0;        // the term, in [0, 1]; 1 when nothing is expected
  std::string mode;          // "all_per_frame" or "per_contact"
  int expected_frames = 0;   // frames with at least one expected contact
  int satisfied_frames = 0;  // of those, frames with every expected contact made
  int expected_pairs = 0;    // expected (frame, contact) pairs
  int satisfied_pairs = 0;   // of those, pairs made
  std::vector<ContactCount> per_contact;
  bool applicable = true;  // false: no contact expected at any frame used
};

struct FitnessResult {
  double fitness = 0.0;     // gate * product
  double product = 0.0;     // R_pos R_vel R_contact R_root,pos R_root,ori R_leg R_obj (ungated)
  double gate = 0.0;        // 1 = passed, 0 = fall or early termination
  std::string gate_reason;  // "" when the gate passed, else "fall: ..." / "early_termination: ..."
  // The archive's threshold (paper: tau_f; the task's, FitnessOptions::TauF) and whether this
  // rollout clears it: gate passed and fitness >= tau_f.
  double tau_f = 0.5;
  bool elite = false;

  int frames_used = 0;       // frames compared (the rollout's frames, at most the reference's)
  int reference_frames = 0;  // frames of the reference
  double fps = 0.0;

  KernelTerm pos;       // key body positions
  KernelTerm vel;       // key body (link) linear velocities
  ContactTerm contact;  // expected contacts
  KernelTerm root_pos;  // pelvis position
  KernelTerm root_ori;  // pelvis orientation (geodesic angle)
  KernelTerm leg;       // the 12 leg joint angles
  KernelTerm obj;       // object 6-DoF pose

  // Term values in the paper's order (pos, vel, contact, root_pos, root_ori, leg, obj).
  std::array<double, 7> TermValues() const;
};

// The JSON names of the terms, in the paper's order.
inline constexpr std::array<std::string_view, 7> kTermNames = {
    "pos", "vel", "contact", "root_pos", "root_ori", "leg", "obj"};

nlohmann::json ToJson(const FitnessResult& result);
// Throws dart::Error naming the missing or mistyped key.
FitnessResult FitnessResultFromJson(const nlohmann::json& json);

}  // namespace dart::fitness
