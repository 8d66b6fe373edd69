#include "dart/fitness/fitness_function.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <utility>

#include "dart/core/error.h"
#include "dart/motion/forward_kinematics.h"
#include "dart/motion/g1_joints.h"
#include "dart/robot/robot_model.h"

namespace dart::fitness {
namespace {

using motion::Clip;

// The 12 leg joints are the first 12 of the canonical order (left leg, then right leg).
constexpr int kNumLegJoints = 12;

std::string JoinNames(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

// Whether a clip lacks what R_pos / R_vel read: body poses, linear velocities, a key body.
bool LacksBodies(const Clip& clip, const std::vector<std::string>& bodies) {
  if (!clip.has_bodies() || clip.body_lin_vel_w.cols() != clip.body_pos_w.cols() ||
      clip.body_lin_vel_w.rows() != clip.body_pos_w.rows()) {
    return true;
  }
  return std::any_of(bodies.begin(), bodies.end(),
                     [&](const std::string& b) { return clip.BodyIndex(b) < 0; });
}

// A validated copy of `clip` with body states for `bodies`.
Clip Prepare(const Clip* clip, const char* role, const std::vector<std::string>& bodies,
             ForwardKinematicsMode fk, const mjModel* model) {
  if (clip == nullptr) Fail("fitness: no {} clip given", role);
  if (clip->joint_pos.cols() != motion::kG1NumJoints) {
    Fail("fitness: the {} has {} joint columns, expected the {} G1 joints", role,
         clip->joint_pos.cols(), motion::kG1NumJoints);
  }
  Clip out = *clip;
  motion::ValidateClip(out, std::string("fitness: ") + role);
  if (fk == ForwardKinematicsMode::kAlways || LacksBodies(out, bodies)) {
    motion::ComputeForwardKinematics(model, out);
  }
  for (const auto& b : bodies) {
    if (out.BodyIndex(b) < 0) {
      const std::string near = NearestName(b, out.body_names);
      Fail("fitness: key body '{}' is not a body of the robot model{}", b,
           near.empty() ? "" : fmt::format(" (did you mean '{}'?)", near));
    }
  }
  return out;
}

// Aggregates per-frame squared errors into a kernel term (docs/fitness.md).
KernelTerm Aggregate(const std::vector<double>& e2, double sigma, TimeAggregation aggregation) {
  KernelTerm term;
  term.sigma = sigma;
  const double n = static_cast<double>(e2.size());
  const double inv_s2 = 1.0 / (sigma * sigma);
  double sum = 0.0, kernel_sum = 0.0, max_e2 = 0.0;
  for (double v : e2) {
    sum += v;
    kernel_sum += std::exp(-v * inv_s2);
    max_e2 = std::max(max_e2, v);
  }
  term.mean_sq_error = sum / n;
  term.rms_error = std::sqrt(term.mean_sq_error);
  term.max_error = std::sqrt(max_e2);
  term.value = aggregation == TimeAggregation::kMeanOfKernels
                   ? kernel_sum / n
                   : std::exp(-term.mean_sq_error * inv_s2);
  return term;
}

KernelTerm NotApplicable(double sigma) {
  KernelTerm term;
  term.sigma = sigma;
  term.applicable = false;
  return term;
}

// Geodesic angle between two orientations, in [0, pi] (the sign of a quaternion is ignored).
double Angle(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return a.angularDistance(b);
}

// Key body b's position in the comparison frame at frame t.
Eigen::Vector3d KeyBodyPos(const Clip& c, int t, int b, BodyFrame frame) {
  const Eigen::Vector3d p = c.BodyPos(t, b);
  if (frame == BodyFrame::kWorld) return p;
  return c.RootQuat(t).conjugate() * (p - c.RootPos(t));
}

ContactTerm ScoreContacts(const ContactExpectation& expect, const Clip& rollout, int frames,
                          int reference_frames, const FitnessOptions& options) {
  ContactTerm term;
  term.mode = ToString(options.contact_mode);
  const auto k = static_cast<Eigen::Index>(expect.names.size());
  if (k == 0) {
    if (expect.mask.size() > 0) Fail("fitness: a contact mask is given but no contact names");
    term.applicable = false;
    return term;
  }
  if (expect.mask.rows() != reference_frames || expect.mask.cols() != k) {
    Fail(
        "fitness: the contact expectation mask is {}x{}, expected {}x{} (reference frames x "
        "expected contact names)",
        expect.mask.rows(), expect.mask.cols(), reference_frames, k);
  }
  std::set<std::string> seen;
  std::vector<Eigen::Index> column;
  for (const auto& name : expect.names) {
    if (!seen.insert(name).second) Fail("fitness: expected contact '{}' is listed twice", name);
    if (rollout.contacts.cols() > 0 && rollout.contact_names.empty()) {
      Fail("fitness: the rollout's contact flags have no contact_names, cannot find '{}'", name);
    }
    const auto it = std::find(rollout.contact_names.begin(), rollout.contact_names.end(), name);
    if (it == rollout.contact_names.end()) {
      const std::string near = NearestName(name, rollout.contact_names);
      Fail("fitness: the rollout has no contact flags named '{}' (it has: {}){}", name,
           JoinNames(rollout.contact_names),
           near.empty() ? "" : fmt::format("; did you mean '{}'?", near));
    }
    column.push_back(it - rollout.contact_names.begin());
    term.per_contact.push_back(ContactCount{name, 0, 0});
  }
  const double thr = options.contact_threshold;
  for (int t = 0; t < frames; ++t) {
    int expected = 0, made = 0;
    for (Eigen::Index c = 0; c < k; ++c) {
      if (!(expect.mask(t, c) > thr)) continue;
      bool ok = false;
      const int s = options.contact_slack_frames;
      for (int u = std::max(0, t - s); u <= std::min(frames - 1, t + s) && !ok; ++u) {
        ok = rollout.contacts(u, column[static_cast<size_t>(c)]) > thr;
      }
      ++expected;
      made += ok ? 1 : 0;
      ++term.per_contact[static_cast<size_t>(c)].expected_frames;
      term.per_contact[static_cast<size_t>(c)].made_frames += ok ? 1 : 0;
    }
    if (expected == 0) continue;
    ++term.expected_frames;
    term.satisfied_frames += made == expected ? 1 : 0;
    term.expected_pairs += expected;
    term.satisfied_pairs += made;
  }
  term.applicable = term.expected_frames > 0;
  if (!term.applicable) return term;
  term.value = options.contact_mode == ContactMode::kAllPerFrame
                   ? static_cast<double>(term.satisfied_frames) / term.expected_frames
                   : static_cast<double>(term.satisfied_pairs) / term.expected_pairs;
  return term;
}

}  // namespace

ContactExpectation ContactExpectation::Always(std::vector<std::string> names, int frames) {
  ContactExpectation e;
  e.mask = motion::RowMatrix::Ones(frames, static_cast<Eigen::Index>(names.size()));
  e.names = std::move(names);
  return e;
}

FitnessFunction::FitnessFunction(FitnessOptions options, const mjModel* model)
    : options_(std::move(options)), model_(model) {
  if (model_ == nullptr) {
    owned_model_ = std::make_unique<robot::RobotModel>(robot::RobotModel::Load());
    model_ = owned_model_->model();
  }
}

FitnessFunction::~FitnessFunction() = default;
FitnessFunction::FitnessFunction(FitnessFunction&&) noexcept = default;
FitnessFunction& FitnessFunction::operator=(FitnessFunction&&) noexcept = default;

FitnessResult FitnessFunction::Evaluate(const FitnessInputs& in) const {
  const std::vector<std::string> bodies = options_.KeyBodies();
  const Clip ref = Prepare(in.reference, "reference", bodies, options_.forward_kinematics, model_);
  const Clip roll = Prepare(in.rollout, "rollout", bodies, options_.forward_kinematics, model_);
  if (std::abs(ref.fps - roll.fps) > 1e-9 * ref.fps) {
    Fail(
        "fitness: the reference is at {} fps but the rollout at {} fps; resample one of them "
        "(dart::motion::Resample) so that frame t of both is the same time",
        ref.fps, roll.fps);
  }
  const int t_ref = ref.frames();
  const int n = roll.frames();
  if (n > t_ref) {
    Fail(
        "fitness: the rollout has {} frames but the reference only {}; frame t of the rollout "
        "must track frame t of the reference",
        n, t_ref);
  }
  if (ref.has_object() && !roll.has_object()) {
    Fail("fitness: the reference has an object (object_pos_w) but the rollout has none");
  }

  FitnessResult r;
  r.frames_used = n;
  r.reference_frames = t_ref;
  r.fps = ref.fps;

  std::vector<int> ref_idx, roll_idx;
  for (const auto& b : bodies) {
    ref_idx.push_back(ref.BodyIndex(b));
    roll_idx.push_back(roll.BodyIndex(b));
  }
  const double nb = static_cast<double>(bodies.size());
  std::vector<double> e_pos(n), e_vel(n), e_root_pos(n), e_root_ori(n), e_leg(n), e_obj(n);
  for (int t = 0; t < n; ++t) {
    double pos = 0.0, vel = 0.0;
    for (size_t i = 0; i < bodies.size(); ++i) {
      pos += (KeyBodyPos(roll, t, roll_idx[i], options_.key_body_frame) -
              KeyBodyPos(ref, t, ref_idx[i], options_.key_body_frame))
                 .squaredNorm();
      vel += (roll.body_lin_vel_w.block<1, 3>(t, 3 * roll_idx[i]) -
              ref.body_lin_vel_w.block<1, 3>(t, 3 * ref_idx[i]))
                 .squaredNorm();
    }
    e_pos[t] = pos / nb;
    e_vel[t] = vel / nb;
    e_root_pos[t] = (roll.RootPos(t) - ref.RootPos(t)).squaredNorm();
    const double ori = Angle(roll.RootQuat(t), ref.RootQuat(t));
    e_root_ori[t] = ori * ori;
    e_leg[t] =
        (roll.joint_pos.row(t).head(kNumLegJoints) - ref.joint_pos.row(t).head(kNumLegJoints))
            .squaredNorm() /
        kNumLegJoints;
    if (ref.has_object()) {
      const double angle = Angle(roll.ObjectQuat(t), ref.ObjectQuat(t));
      e_obj[t] = (roll.ObjectPos(t) - ref.ObjectPos(t)).squaredNorm() +
                 options_.object_orientation_weight * angle * angle;
    }
  }
  const TimeAggregation agg = options_.time_aggregation;
  r.pos = Aggregate(e_pos, options_.sigma_key_body_pos, agg);
  r.vel = Aggregate(e_vel, options_.sigma_link_vel, agg);
  r.root_pos = Aggregate(e_root_pos, options_.sigma_root_pos, agg);
  r.root_ori = Aggregate(e_root_ori, options_.sigma_root_ori, agg);
  r.leg = Aggregate(e_leg, options_.sigma_leg_joints, agg);
  r.obj = ref.has_object() ? Aggregate(e_obj, options_.sigma_object_pose, agg)
                           : NotApplicable(options_.sigma_object_pose);
  r.contact = ScoreContacts(in.contacts, roll, n, t_ref, options_);

  const auto values = r.TermValues();
  r.product = std::accumulate(values.begin(), values.end(), 1.0, std::multiplies<>());

  std::vector<std::string> reasons;
  const std::string why = in.termination_reason.empty() ? "" : ": " + in.termination_reason;
  if (in.fell) reasons.push_back("fall" + why);
  if (n < t_ref) {
    reasons.push_back(
        fmt::format("early_termination: the rollout has {} of the reference's {} frames{}", n,
                    t_ref, in.fell ? "" : why));
  } else if (in.terminated_early && !in.fell) {
    reasons.push_back("early_termination" + why);
  }
  r.gate = reasons.empty() ? 1.0 : 0.0;
  for (const auto& s : reasons) r.gate_reason += (r.gate_reason.empty() ? "" : "; ") + s;
  r.fitness = r.gate * r.product;
  r.tau_f = options_.TauF(in.task);
  r.elite = r.gate > 0 && r.fitness >= r.tau_f;  // a fall or early end is never elite
  return r;
}

}  // namespace dart::fitness
