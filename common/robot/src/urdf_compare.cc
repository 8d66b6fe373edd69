#include "dart/robot/urdf_compare.h"

#include <fmt/format.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include "dart/core/error.h"
#include "dart/robot/mjcf_custom.h"

namespace dart::robot {
namespace {

using Eigen::Matrix3d;
using Eigen::Quaterniond;
using Eigen::Vector3d;

// A rigid transform: p_parent = rot * p_child + pos.
struct Frame {
  Vector3d pos = Vector3d::Zero();
  Quaterniond rot = Quaterniond::Identity();
  Frame operator*(const Frame& child) const {
    return Frame{pos + rot * child.pos, (rot * child.rot).normalized()};
  }
};

Frame FromPose(const urdf::Pose& p) {
  double x = 0, y = 0, z = 0, w = 1;
  p.rotation.getQuaternion(x, y, z, w);
  return Frame{Vector3d(p.position.x, p.position.y, p.position.z), Quaterniond(w, x, y, z)};
}

Quaterniond MjQuat(const mjtNum* q) { return Quaterniond(q[0], q[1], q[2], q[3]).normalized(); }
Vector3d MjVec(const mjtNum* v) { return Vector3d(v[0], v[1], v[2]); }

double AngleBetween(const Quaterniond& a, const Quaterniond& b) {
  const double dot = std::min(1.0, std::abs(a.normalized().dot(b.normalized())));
  return 2.0 * std::acos(dot);
}

std::string Fmt(double v) { return fmt::format("{:.6g}", v); }
std::string Fmt(const Vector3d& v) {
  return fmt::format("({:.6g}, {:.6g}, {:.6g})", v.x(), v.y(), v.z());
}
std::string FmtQuat(const Quaterniond& q) {
  // wxyz, sign fixed so w >= 0 for a stable print.
  const double s = q.w() < 0 ? -1.0 : 1.0;
  return fmt::format("({:.6g}, {:.6g}, {:.6g}, {:.6g})", s * q.w(), s * q.x(), s * q.y(),
                     s * q.z());
}

// Mass, centre of mass and inertia about the centre of mass, all in one body frame.
struct MassProps {
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();
  Matrix3d inertia = Matrix3d::Zero();
};

MassProps Combine(const std::vector<MassProps>& parts) {
  MassProps total;
  for (const MassProps& p : parts) {
    total.mass += p.mass;
    total.com += p.mass * p.com;
  }
  if (total.mass <= 0.0) return total;
  total.com /= total.mass;
  for (const MassProps& p : parts) {
    const Vector3d d = p.com - total.com;
    total.inertia +=
        p.inertia + p.mass * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  return total;
}

std::string FmtPrincipal(const Matrix3d& inertia) {
  Eigen::SelfAdjointEigenSolver<Matrix3d> solver(inertia);
  const Vector3d e = solver.eigenvalues();
  return fmt::format("principal ({:.6g}, {:.6g}, {:.6g})", e[2], e[1], e[0]);
}

class Comparer {
 public:
  Comparer(const RobotModel& robot, const UrdfTolerances& tol)
      : robot_(robot), m_(robot.model()), tol_(tol) {}

  void Check(ItemReport& item, std::string field, double error, double tolerance, std::string urdf,
             std::string model, const std::set<std::string>& declared = {}) {
    FieldCheck c{std::move(field), CheckStatus::kOk, std::move(urdf), std::move(model), error,
                 tolerance};
    if (!(error <= tolerance)) {  // NaN counts as a mismatch
      c.status = declared.count(c.field) ? CheckStatus::kDeclared : CheckStatus::kMismatch;
    }
    item.checks.push_back(std::move(c));
  }

  void Fail(ItemReport& item, std::string field, std::string urdf, std::string model) {
    item.checks.push_back(FieldCheck{std::move(field), CheckStatus::kMismatch, std::move(urdf),
                                     std::move(model), 1.0, 0.0});
  }

  UrdfComparison Run(const urdf::ModelInterface& urdf_model, const std::string& urdf_path);

 private:
  std::set<std::string> Declared(const std::string& joint) const {
    const auto text = CustomText(m_, "urdf_deviation." + joint);
    if (!text) return {};
    const auto words = SplitWords(*text);
    return std::set<std::string>(words.begin(), words.end());
  }

  int BodyOf(const std::string& name) const { return mj_name2id(m_, mjOBJ_BODY, name.c_str()); }

  void CompareJoint(const urdf::Joint& j, ItemReport& item);
  void CompareBodyInertia(int body, const std::vector<MassProps>& parts,
                          const std::vector<std::string>& merged_names, ItemReport& item);

  const RobotModel& robot_;
  const mjModel* m_;
  UrdfTolerances tol_;
  // Each URDF link that maps to a model body: the body id and the link's frame in that body.
  std::map<std::string, std::pair<int, Frame>> placement_;
};

void Comparer::CompareJoint(const urdf::Joint& j, ItemReport& item) {
  const int jid = mj_name2id(m_, mjOBJ_JOINT, j.name.c_str());
  if (jid < 0) {
    Fail(item, "presence", "revolute joint", "absent");
    return;
  }
  const std::set<std::string> declared = Declared(j.name);
  const bool slide = j.type == urdf::Joint::PRISMATIC;
  const int want_type = slide ? mjJNT_SLIDE : mjJNT_HINGE;
  if (m_->jnt_type[jid] != want_type) {
    Fail(item, "type", slide ? "prismatic" : "revolute",
         fmt::format("mjtJoint {}", m_->jnt_type[jid]));
  }

  // Parent and child: the child link must be the joint's body, the parent link must map onto the
  // body's parent (directly or through merged fixed links).
  const int body = m_->jnt_bodyid[jid];
  const std::string body_name = mj_id2name(m_, mjOBJ_BODY, body);
  if (body_name != j.child_link_name) Fail(item, "child", j.child_link_name, body_name);
  const auto parent = placement_.find(j.parent_link_name);
  const int model_parent = m_->body_parentid[body];
  if (parent == placement_.end() || parent->second.first != model_parent) {
    Fail(item, "parent", j.parent_link_name, mj_id2name(m_, mjOBJ_BODY, model_parent));
  } else {
    // The child body's frame in its parent body, as the URDF says and as the model has it.
    const Frame expected = parent->second.second * FromPose(j.parent_to_joint_origin_transform);
    const Vector3d pos = MjVec(m_->body_pos + 3 * body);
    const Quaterniond rot = MjQuat(m_->body_quat + 4 * body);
    Check(item, "origin_pos", (pos - expected.pos).norm(), tol_.length, Fmt(expected.pos), Fmt(pos),
          declared);
    Check(item, "origin_rot", AngleBetween(rot, expected.rot), tol_.angle, FmtQuat(expected.rot),
          FmtQuat(rot), declared);
  }
  // URDF joints sit at the child link origin: the MuJoCo joint must too.
  const Vector3d anchor = MjVec(m_->jnt_pos + 3 * jid);
  Check(item, "anchor", anchor.norm(), tol_.length, Fmt(Vector3d::Zero().eval()), Fmt(anchor),
        declared);

  const Vector3d urdf_axis = Vector3d(j.axis.x, j.axis.y, j.axis.z).normalized();
  const Vector3d axis = MjVec(m_->jnt_axis + 3 * jid).normalized();
  const double axis_angle = std::acos(std::clamp(urdf_axis.dot(axis), -1.0, 1.0));
  Check(item, "axis", axis_angle, tol_.angle, Fmt(urdf_axis), Fmt(axis), declared);

  const bool urdf_limited = j.type != urdf::Joint::CONTINUOUS && j.limits;
  if (urdf_limited) {
    if (!m_->jnt_limited[jid]) {
      Fail(item, "lower", Fmt(j.limits->lower), "unlimited");
    } else {
      const double lo = m_->jnt_range[2 * jid];
      const double hi = m_->jnt_range[2 * jid + 1];
      Check(item, "lower", std::abs(lo - j.limits->lower), tol_.angle, Fmt(j.limits->lower),
            Fmt(lo), declared);
      Check(item, "upper", std::abs(hi - j.limits->upper), tol_.angle, Fmt(j.limits->upper),
            Fmt(hi), declared);
    }
  }
  if (j.limits && j.limits->effort > 0.0) {
    int actuator = -1;
    for (int a = 0; a < m_->nu; ++a) {
      if (m_->actuator_trntype[a] == mjTRN_JOINT && m_->actuator_trnid[2 * a] == jid) actuator = a;
    }
    if (actuator < 0) {
      Fail(item, "effort", Fmt(j.limits->effort), "no actuator");
    } else {
      const double effort =
          m_->actuator_ctrlrange[2 * actuator + 1] * m_->actuator_gear[6 * actuator];
      Check(item, "effort", std::abs(effort - j.limits->effort) / j.limits->effort, tol_.limit_rel,
            Fmt(j.limits->effort), Fmt(effort), declared);
    }
  }
  if (j.limits && j.limits->velocity > 0.0) {
    const auto index = robot_.joints().Find(j.name);
    if (!index) {
      Fail(item, "velocity", Fmt(j.limits->velocity), "not in the joint table");
    } else {
      const double velocity = robot_.joints()[*index].velocity;
      Check(item, "velocity", std::abs(velocity - j.limits->velocity) / j.limits->velocity,
            tol_.limit_rel, Fmt(j.limits->velocity), Fmt(velocity), declared);
    }
  }
}

void Comparer::CompareBodyInertia(int body, const std::vector<MassProps>& parts,
                                  const std::vector<std::string>& merged_names, ItemReport& item) {
  const MassProps urdf = Combine(parts);
  const double mass = m_->body_mass[body];
  const Vector3d com = MjVec(m_->body_ipos + 3 * body);
  const Matrix3d rot = MjQuat(m_->body_iquat + 4 * body).toRotationMatrix();
  const Matrix3d inertia = rot * MjVec(m_->body_inertia + 3 * body).asDiagonal() * rot.transpose();
  if (!merged_names.empty()) {
    std::string names;
    for (const std::string& n : merged_names) names += (names.empty() ? "" : ", ") + n;
    item.note = fmt::format("includes merged {}", names);
  }
  const double mass_scale = std::max(urdf.mass, 1e-9);
  Check(item, "mass", std::abs(mass - urdf.mass) / mass_scale, tol_.mass_rel, Fmt(urdf.mass),
        Fmt(mass));
  if (urdf.mass <= 0.0) return;
  Check(item, "com", (com - urdf.com).norm(), tol_.length, Fmt(urdf.com), Fmt(com));
  const double scale = std::max(urdf.inertia.diagonal().maxCoeff(), 1e-12);
  Check(item, "inertia", (inertia - urdf.inertia).cwiseAbs().maxCoeff() / scale, tol_.inertia_rel,
        FmtPrincipal(urdf.inertia), FmtPrincipal(inertia));
}

UrdfComparison Comparer::Run(const urdf::ModelInterface& u, const std::string& urdf_path) {
  UrdfComparison out;
  out.urdf_path = urdf_path;
  out.model_path = robot_.path();
  out.tolerances = tol_;

  // Walk the URDF tree from the root, placing every link in a model body.
  const urdf::LinkConstSharedPtr root = u.getRoot();
  std::vector<urdf::LinkConstSharedPtr> order;
  // Depth-first, children in file order: the report reads limb by limb.
  std::vector<urdf::LinkConstSharedPtr> stack{root};
  std::map<std::string, std::string> merged_into;  // link -> body it is folded into
  std::set<std::string> missing;
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    order.push_back(link);
    const int body = BodyOf(link->name);
    if (body > 0) {
      placement_[link->name] = {body, Frame{}};
    } else if (link->parent_joint && link->parent_joint->type == urdf::Joint::FIXED &&
               placement_.count(link->parent_joint->parent_link_name)) {
      const auto& [parent_body, parent_frame] = placement_[link->parent_joint->parent_link_name];
      placement_[link->name] = {
          parent_body,
          parent_frame * FromPose(link->parent_joint->parent_to_joint_origin_transform)};
      merged_into[link->name] = mj_id2name(m_, mjOBJ_BODY, parent_body);
    } else {
      missing.insert(link->name);
    }
    for (auto j = link->child_joints.rbegin(); j != link->child_joints.rend(); ++j) {
      if (const urdf::LinkConstSharedPtr child = u.getLink((*j)->child_link_name)) {
        stack.push_back(child);
      }
    }
  }

  // Links: mass properties composed per model body.
  std::map<int, std::vector<MassProps>> parts;
  std::map<int, std::vector<std::string>> merged_names;
  for (const urdf::LinkConstSharedPtr& link : order) {
    const auto it = placement_.find(link->name);
    if (it == placement_.end() || !link->inertial) continue;
    const auto& [body, frame] = it->second;
    const urdf::Inertial& in = *link->inertial;
    const Frame com_frame = frame * FromPose(in.origin);
    Matrix3d local;
    local << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    const Matrix3d r = com_frame.rot.toRotationMatrix();
    parts[body].push_back(MassProps{in.mass, com_frame.pos, r * local * r.transpose()});
    if (merged_into.count(link->name)) merged_names[body].push_back(link->name);
  }
  for (const urdf::LinkConstSharedPtr& link : order) {
    ItemReport item;
    item.name = link->name;
    if (missing.count(link->name)) {
      Fail(item, "presence", "link", "absent (no body, not fixed to one)");
    } else if (const auto merged = merged_into.find(link->name); merged != merged_into.end()) {
      item.status = CheckStatus::kMerged;
      const double mass = link->inertial ? link->inertial->mass : 0.0;
      item.note = fmt::format("merged into {} ({} kg)", merged->second, Fmt(mass));
      // A merged sensor frame with a site of its name: the site must sit where the URDF says.
      const int site = mj_name2id(m_, mjOBJ_SITE, link->name.c_str());
      if (site >= 0) {
        const auto& [body, frame] = placement_[link->name];
        item.note += fmt::format(", site {}", link->name);
        if (m_->site_bodyid[site] != body) {
          Fail(item, "site_body", merged->second,
               mj_id2name(m_, mjOBJ_BODY, m_->site_bodyid[site]));
        } else {
          const Vector3d pos = MjVec(m_->site_pos + 3 * site);
          Check(item, "site_pos", (pos - frame.pos).norm(), tol_.length, Fmt(frame.pos), Fmt(pos));
        }
      }
    } else {
      const int body = placement_[link->name].first;
      CompareBodyInertia(body, parts[body], merged_names[body], item);
    }
    out.links.push_back(std::move(item));
  }
  // Bodies of the model that the URDF does not have.
  for (int b = 1; b < m_->nbody; ++b) {
    const std::string name = mj_id2name(m_, mjOBJ_BODY, b);
    if (!u.getLink(name)) {
      ItemReport item;
      item.name = name;
      Fail(item, "presence", "absent", "body");
      out.links.push_back(std::move(item));
    }
  }

  // Joints, in the same depth-first order: each link's parent joint.
  for (const urdf::LinkConstSharedPtr& link : order) {
    if (const urdf::JointSharedPtr& j = link->parent_joint) {
      ItemReport item;
      item.name = j->name;
      if (j->type == urdf::Joint::FIXED) {
        item.status = CheckStatus::kMerged;
        const auto merged = merged_into.find(j->child_link_name);
        item.note =
            merged != merged_into.end()
                ? fmt::format("fixed: {} merged into {}", j->child_link_name, merged->second)
                : fmt::format("fixed: {} is a body of its own", j->child_link_name);
      } else if (j->type == urdf::Joint::FLOATING) {
        if (m_->jnt_type[0] != mjJNT_FREE) Fail(item, "type", "floating", "no free joint");
      } else if (j->type == urdf::Joint::PLANAR) {
        Fail(item, "type", "planar", "unsupported");
      } else {
        CompareJoint(*j, item);
      }
      out.joints.push_back(std::move(item));
    }
  }
  // Actuated joints of the model the URDF does not have.
  for (const JointInfo& info : robot_.joints()) {
    if (!u.getJoint(info.name)) {
      ItemReport item;
      item.name = info.name;
      Fail(item, "presence", "absent", "actuated joint");
      out.joints.push_back(std::move(item));
    }
  }

  for (auto* items : {&out.joints, &out.links}) {
    for (ItemReport& item : *items) {
      for (const FieldCheck& c : item.checks) {
        if (c.status == CheckStatus::kMismatch) {
          item.status = CheckStatus::kMismatch;
          ++out.mismatches;
        } else if (c.status == CheckStatus::kDeclared) {
          if (item.status == CheckStatus::kOk) item.status = CheckStatus::kDeclared;
          ++out.declared;
        }
      }
    }
  }
  out.merged = static_cast<int>(merged_into.size());
  return out;
}

nlohmann::json ItemJson(const ItemReport& item) {
  nlohmann::json checks = nlohmann::json::array();
  for (const FieldCheck& c : item.checks) {
    checks.push_back({{"field", c.field},
                      {"status", ToString(c.status)},
                      {"urdf", c.urdf},
                      {"model", c.model},
                      {"error", c.error},
                      {"tolerance", c.tolerance}});
  }
  nlohmann::json j = {{"name", item.name}, {"status", ToString(item.status)}, {"checks", checks}};
  if (!item.note.empty()) j["note"] = item.note;
  return j;
}

// One line per item: ok items show a summary, others every check that failed or is declared.
std::string ItemLine(const ItemReport& item) {
  std::string details;
  for (const FieldCheck& c : item.checks) {
    if (c.status == CheckStatus::kOk) continue;
    details += fmt::format("{}{}: urdf {} model {}", details.empty() ? "" : "; ", c.field, c.urdf,
                           c.model);
  }
  if (details.empty()) {
    // All checks passed: summarise the model's values.
    std::map<std::string, std::string> v;
    for (const FieldCheck& c : item.checks) v[c.field] = c.model;
    if (v.count("mass")) {
      details = fmt::format("mass {} kg", v["mass"]);
    } else if (v.count("lower") && v.count("effort") && v.count("velocity")) {
      details = fmt::format("range [{}, {}] rad, effort {} N m, velocity {} rad/s", v["lower"],
                            v["upper"], v["effort"], v["velocity"]);
    }
  }
  if (!item.note.empty()) details = details.empty() ? item.note : details + " (" + item.note + ")";
  return fmt::format("  {:<28} {:<9} {}\n", item.name, ToString(item.status), details);
}

}  // namespace

const char* ToString(CheckStatus s) {
  switch (s) {
    case CheckStatus::kOk:
      return "ok";
    case CheckStatus::kDeclared:
      return "declared";
    case CheckStatus::kMerged:
      return "merged";
    case CheckStatus::kMismatch:
      return "MISMATCH";
  }
  return "?";
}

nlohmann::json UrdfComparison::ToJson() const {
  nlohmann::json j;
  j["urdf"] = urdf_path;
  j["model"] = model_path;
  j["tolerances"] = {{"angle_rad", tolerances.angle},
                     {"length_m", tolerances.length},
                     {"mass_relative", tolerances.mass_rel},
                     {"inertia_relative_to_largest_moment", tolerances.inertia_rel},
                     {"effort_velocity_relative", tolerances.limit_rel}};
  j["joints"] = nlohmann::json::array();
  for (const ItemReport& item : joints) j["joints"].push_back(ItemJson(item));
  j["links"] = nlohmann::json::array();
  for (const ItemReport& item : links) j["links"].push_back(ItemJson(item));
  j["mismatches"] = mismatches;
  j["declared"] = declared;
  j["merged"] = merged;
  j["agrees"] = Agrees();
  return j;
}

std::string UrdfComparison::ToTable() const {
  std::string s = fmt::format("model {}\nurdf  {}\n", model_path, urdf_path);
  s += fmt::format(
      "tolerances: angle {} rad, length {} m, mass {} relative, inertia {} of the largest moment, "
      "effort/velocity {} relative\n",
      tolerances.angle, tolerances.length, tolerances.mass_rel, tolerances.inertia_rel,
      tolerances.limit_rel);
  s += fmt::format("\njoints ({})\n", joints.size());
  for (const ItemReport& item : joints) s += ItemLine(item);
  s += fmt::format("\nlinks ({})\n", links.size());
  for (const ItemReport& item : links) s += ItemLine(item);
  s +=
      fmt::format("\n{}: {} mismatches, {} declared deviations, {} URDF links merged\n",
                  Agrees() ? "agrees within tolerance" : "DISAGREES", mismatches, declared, merged);
  return s;
}

UrdfComparison CompareWithUrdf(const RobotModel& model, const std::string& urdf_path,
                               const UrdfTolerances& tolerances) {
  if (!std::filesystem::exists(urdf_path)) dart::Fail("{}: URDF file not found", urdf_path);
  const urdf::ModelInterfaceSharedPtr u = urdf::parseURDFFile(urdf_path);
  if (!u || !u->getRoot()) {
    dart::Fail("{}: urdfdom could not parse the URDF (its messages are printed above)", urdf_path);
  }
  Comparer comparer(model, tolerances);
  return comparer.Run(*u, urdf_path);
}

}  // namespace dart::robot
