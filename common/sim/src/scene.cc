#include "dart/sim/scene.h"

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "dart/core/error.h"
#include "dart/core/paths.h"
#include "dart/robot/mjcf_custom.h"
#include "dart/sim/contacts.h"

namespace dart::sim {
namespace {

namespace fs = std::filesystem;

constexpr const char* kSceneName = "dart_scene.xml";

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) Fail("{}: robot file not found or not readable", path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// mjVFS holds 2000 names of 1000 bytes: keep it on the heap; mj_deleteVFS frees the buffers.
struct VfsDeleter {
  void operator()(mjVFS* vfs) const {
    mj_deleteVFS(vfs);
    delete vfs;
  }
};
using VfsPtr = std::unique_ptr<mjVFS, VfsDeleter>;

void AddToVfs(mjVFS* vfs, const std::string& name, const std::string& text) {
  // MuJoCo 2.2.2's mj_addFileVFS fails (-1) on these files; an empty file filled by hand works.
  const int rc = mj_makeEmptyFileVFS(vfs, name.c_str(), static_cast<int>(text.size()));
  if (rc != 0) Fail("{}: could not add to MuJoCo's virtual file system (code {})", name, rc);
  const int index = mj_findFileVFS(vfs, name.c_str());
  if (index < 0) Fail("{}: not found in MuJoCo's virtual file system after adding it", name);
  std::memcpy(vfs->filedata[index], text.data(), text.size());
}

std::string Num(double x) { return fmt::format("{:.17g}", x); }

// World-frame rotation vector from a to b divided by dt (the short way round).
Eigen::Vector3d AngularVelocityWorld(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b,
                                     double dt) {
  Eigen::Quaterniond d = b * a.conjugate();
  if (d.w() < 0) d.coeffs() = -d.coeffs();
  const Eigen::Vector3d v = d.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v / dt;
  return v / s * (2.0 * std::atan2(s, d.w())) / dt;
}

Eigen::Quaterniond RowQuat(const motion::RowMatrix& m, int row) {
  return motion::QuatFromWxyz(m.row(row).data()).normalized();
}

// Within this of the floor (m) a box's lowest corner counts as lying on it (SetState).
constexpr double kBoxRestHeight = 0.01;

// The height of a box's lowest corner: its centre's height less the half extents projected on
// the world's vertical.
double BoxLowestPoint(const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat,
                      const Eigen::Vector3d& size) {
  const Eigen::Vector3d up = quat.toRotationMatrix().transpose() * Eigen::Vector3d::UnitZ();
  return pos.z() - 0.5 * size.cwiseProduct(up.cwiseAbs()).sum();
}

void CheckRows(const motion::RowMatrix& m, int rows, int cols, const char* what) {
  if (m.rows() != rows || m.cols() != cols) {
    Fail("clip: {} is {} x {}, expected {} x {}", what, m.rows(), m.cols(), rows, cols);
  }
}

std::string FindName(const mjModel* m, mjtObj type, int count, const std::string& name,
                     const char* what, const std::string& source) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) {
    if (const char* n = mj_id2name(m, type, i)) names.emplace_back(n);
  }
  const std::string nearest = NearestName(name, names);
  if (nearest.empty()) return fmt::format("{}: no {} named \"{}\"", source, what, name);
  return fmt::format("{}: no {} named \"{}\" (did you mean \"{}\"?)", source, what, name, nearest);
}

}  // namespace

SceneOptions SceneOptions::FromConfig(const Config& c) { return FromConfig(c, SceneOptions{}); }

SceneOptions SceneOptions::FromConfig(const Config& c, const SceneOptions& defaults) {
  SceneOptions o = defaults;
  o.robot_file = c.GetString("robot_file", o.robot_file);
  o.with_box = c.GetBool("with_box", o.with_box);
  if (c.Has("box_size")) {
    const std::vector<double> v = c.GetDoubles("box_size", 3, Range::Between(0.01, 5.0));
    o.box_size = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  if (c.Has("box_pos")) {
    const std::vector<double> v = c.GetDoubles("box_pos", 3);
    o.box_pos = Eigen::Vector3d(v[0], v[1], v[2]);
  }
  o.box_mass = c.GetDouble("box_mass", o.box_mass, Range::Between(1e-3, 1e3));
  o.box_friction = c.GetDouble("box_friction", o.box_friction, Range::Between(0.0, 10.0));
  o.box_condim = static_cast<int>(c.GetInt("box_condim", o.box_condim, Range::Between(1, 6)));
  o.timestep = c.GetDouble("timestep", o.timestep, Range::Between(1e-4, 0.05));
  o.decimation = static_cast<int>(c.GetInt("decimation", o.decimation, Range::Between(1, 100)));
  o.max_qvel = c.GetDouble("max_qvel", o.max_qvel, Range::AtLeast(1.0));
  o.max_qacc = c.GetDouble("max_qacc", o.max_qacc, Range::AtLeast(1.0));
  return o;
}

std::string SceneXml(const SceneOptions& o, const std::string& robot_file_name) {
  std::string xml =
      fmt::format("<mujoco model=\"dart_scene\">\n  <include file=\"{}\"/>\n", robot_file_name);
  if (o.with_box) {
    // size is half-lengths in MJCF; mass sets the density, inertia comes from the box shape.
    xml += fmt::format(
        "  <worldbody>\n"
        "    <body name=\"box\" pos=\"{} {} {}\">\n"
        "      <freejoint name=\"box_joint\"/>\n"
        "      <geom name=\"box_geom\" type=\"box\" size=\"{} {} {}\" mass=\"{}\"\n"
        "            friction=\"{} 0.005 0.0001\" condim=\"{}\" contype=\"1\" conaffinity=\"3\"\n"
        "            rgba=\"0.8 0.6 0.3 1\"/>\n"
        "    </body>\n"
        "  </worldbody>\n",
        Num(o.box_pos.x()), Num(o.box_pos.y()), Num(o.box_pos.z()), Num(0.5 * o.box_size.x()),
        Num(0.5 * o.box_size.y()), Num(0.5 * o.box_size.z()), Num(o.box_mass), Num(o.box_friction),
        o.box_condim);
    // MuJoCo combines two geoms' friction by their maximum, so against the floor (1.0) a box's
    // own friction below 1 would be ignored. The box-floor contact is an explicit pair with the
    // box's friction; the excluded world-box contacts would otherwise be generated twice. Hands
    // and feet keep the maximum rule against the box.
    xml += fmt::format(
        "  <contact>\n"
        "    <exclude body1=\"world\" body2=\"box\"/>\n"
        "    <pair geom1=\"box_geom\" geom2=\"floor\" condim=\"{}\" friction=\"{} {} 0.005 0.0001 "
        "0.0001\"/>\n"
        "  </contact>\n",
        o.box_condim, Num(o.box_friction), Num(o.box_friction));
  }
  xml += "</mujoco>\n";
  return xml;
}

Scene::Scene(const SceneOptions& options) : options_(options) {
  if (options_.robot_file.empty()) {
    options_.robot_file = ConfigPath("robots/g1_29dof_robot.xml").string();
  }
  source_ = options_.robot_file;
  if (options_.with_box &&
      (options_.box_size.minCoeff() <= 0 || options_.box_mass <= 0 || options_.box_friction < 0)) {
    Fail(
        "{}: scene box needs positive size and mass and friction >= 0 (size {} {} {}, mass {}, "
        "friction {})",
        source_, options_.box_size.x(), options_.box_size.y(), options_.box_size.z(),
        options_.box_mass, options_.box_friction);
  }
  if (!(options_.timestep > 0) || options_.decimation < 1) {
    Fail("{}: scene timestep must be > 0 and decimation >= 1 (got {}, {})", source_,
         options_.timestep, options_.decimation);
  }
  const std::string robot_name = fs::path(source_).filename().string();
  xml_ = SceneXml(options_, robot_name);

  VfsPtr vfs(new mjVFS);
  mj_defaultVFS(vfs.get());
  AddToVfs(vfs.get(), robot_name, ReadText(source_));
  AddToVfs(vfs.get(), kSceneName, xml_);
  char error[1024] = "";
  mjModel* raw = mj_loadXML(kSceneName, vfs.get(), error, sizeof(error));
  if (!raw) Fail("{}: MuJoCo could not load the scene that includes it: {}", source_, error);
  model_.reset(raw);
  mjModel* m = model_.get();
  m->opt.timestep = options_.timestep;
  data_.reset(mj_makeData(m));
  if (!data_) Fail("{}: MuJoCo could not allocate mjData for the scene", source_);

  joints_ = robot::JointTable::FromModel(m, source_);
  pd_ = PdController(joints_);

  ids_.root_joint = mj_name2id(m, mjOBJ_JOINT, "floating_base_joint");
  if (ids_.root_joint < 0 || m->jnt_type[ids_.root_joint] != mjJNT_FREE) {
    Fail("{}: no free joint \"floating_base_joint\" (the pelvis)", source_);
  }
  ids_.root_qpos = m->jnt_qposadr[ids_.root_joint];
  ids_.root_dof = m->jnt_dofadr[ids_.root_joint];
  ids_.bodies.pelvis = BodyId("pelvis");
  ids_.bodies.torso = BodyId("torso_link");
  ids_.bodies.left_foot = BodyId("left_ankle_roll_link");
  ids_.bodies.right_foot = BodyId("right_ankle_roll_link");
  ids_.bodies.left_hand = BodyId("left_wrist_yaw_link");
  ids_.bodies.right_hand = BodyId("right_wrist_yaw_link");
  ids_.floor_geom = GeomId("floor");
  ids_.left_foot_geom = GeomId("left_foot_collision");
  ids_.right_foot_geom = GeomId("right_foot_collision");
  ids_.left_hand_geom = GeomId("left_hand_collision");
  ids_.right_hand_geom = GeomId("right_hand_collision");
  if (options_.with_box) {
    ids_.box_body = BodyId("box");
    ids_.box_geom = GeomId("box_geom");
    const int joint = m->body_jntadr[ids_.box_body];
    ids_.box_qpos = m->jnt_qposadr[joint];
    ids_.box_dof = m->jnt_dofadr[joint];
  }

  const int left_pitch = BodyId("left_wrist_pitch_link");
  const int right_pitch = BodyId("right_wrist_pitch_link");
  roles_.assign(static_cast<size_t>(m->ngeom), GeomRole::kOther);
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    GeomRole& r = roles_[static_cast<size_t>(g)];
    if (g == ids_.floor_geom) {
      r = GeomRole::kFloor;
    } else if (g == ids_.box_geom) {
      r = GeomRole::kBox;
    } else if (m->body_rootid[body] == ids_.bodies.pelvis) {
      if (body == ids_.bodies.left_hand || body == left_pitch) {
        r = GeomRole::kLeftHand;
      } else if (body == ids_.bodies.right_hand || body == right_pitch) {
        r = GeomRole::kRightHand;
      } else if (body == ids_.bodies.left_foot) {
        r = GeomRole::kLeftFoot;
      } else if (body == ids_.bodies.right_foot) {
        r = GeomRole::kRightFoot;
      } else {
        r = GeomRole::kRobotOther;
      }
    }
  }

  const auto height = robot::CustomNumeric(m, "default_base_height");
  if (!height || height->size() != 1) {
    Fail("{}: no <custom><numeric name=\"default_base_height\"> (one value)", source_);
  }
  default_qpos_ = Eigen::Map<const Eigen::VectorXd>(m->qpos0, m->nq);
  default_qpos_.segment<7>(ids_.root_qpos) << 0, 0, height->front(), 1, 0, 0, 0;
  for (const robot::JointInfo& j : joints_) default_qpos_[j.qpos_adr] = j.default_q;
  ResetToDefault();
}

int Scene::BodyId(const std::string& name) const {
  const int id = mj_name2id(model_.get(), mjOBJ_BODY, name.c_str());
  if (id < 0) throw Error(FindName(model_.get(), mjOBJ_BODY, model_->nbody, name, "body", source_));
  return id;
}

int Scene::GeomId(const std::string& name) const {
  const int id = mj_name2id(model_.get(), mjOBJ_GEOM, name.c_str());
  if (id < 0) throw Error(FindName(model_.get(), mjOBJ_GEOM, model_->ngeom, name, "geom", source_));
  return id;
}

void Scene::ClearStatus() {
  status_ = SimStatus{};
  bad_warnings_ = {data_->warning[mjWARN_BADQPOS].number, data_->warning[mjWARN_BADQVEL].number,
                   data_->warning[mjWARN_BADQACC].number};
}

void Scene::ResetToDefault() {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  mju_copy(d->qpos, default_qpos_.data(), m->nq);
  mj_forward(m, d);
  ClearStatus();
}

void Scene::SetState(const motion::Clip& clip, int frame) {
  const int t = clip.frames();
  if (t < 1) Fail("clip: has no frames");
  if (frame < 0 || frame >= t) Fail("clip: frame {} out of range (the clip has {})", frame, t);
  if (!(clip.fps > 0)) Fail("clip: fps must be > 0 (got {})", clip.fps);
  CheckRows(clip.root_pos, t, 3, "root_pos");
  CheckRows(clip.root_quat, t, 4, "root_quat");
  CheckRows(clip.joint_pos, t, kNumJoints, "joint_pos");
  const bool object = has_box() && clip.has_object();
  if (object) {
    CheckRows(clip.object_pos, t, 3, "object_pos");
    CheckRows(clip.object_quat, t, 4, "object_quat");
  }

  mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  mju_copy(d->qpos, default_qpos_.data(), m->nq);

  const int lo = std::max(0, frame - 1);
  const int hi = std::min(t - 1, frame + 1);
  const double dt = hi > lo ? (hi - lo) / clip.fps : 1.0;
  const bool moving = hi > lo;

  // A free joint's qvel: linear velocity (world frame), then angular velocity (body frame).
  auto set_free = [&](int qadr, int dadr, const motion::RowMatrix& pos,
                      const motion::RowMatrix& quat) {
    const Eigen::Quaterniond q = RowQuat(quat, frame);
    for (int k = 0; k < 3; ++k) d->qpos[qadr + k] = pos(frame, k);
    d->qpos[qadr + 3] = q.w();
    d->qpos[qadr + 4] = q.x();
    d->qpos[qadr + 5] = q.y();
    d->qpos[qadr + 6] = q.z();
    if (!moving) return;
    const Eigen::Vector3d v = (pos.row(hi) - pos.row(lo)).transpose() / dt;
    const Eigen::Vector3d w_world = AngularVelocityWorld(RowQuat(quat, lo), RowQuat(quat, hi), dt);
    const Eigen::Vector3d w_body = q.toRotationMatrix().transpose() * w_world;
    for (int k = 0; k < 3; ++k) {
      d->qvel[dadr + k] = v[k];
      d->qvel[dadr + 3 + k] = w_body[k];
    }
  };
  set_free(ids_.root_qpos, ids_.root_dof, clip.root_pos, clip.root_quat);
  for (const robot::JointInfo& j : joints_) {
    d->qpos[j.qpos_adr] = clip.joint_pos(frame, j.index);
    if (moving) {
      d->qvel[j.dof_adr] = (clip.joint_pos(hi, j.index) - clip.joint_pos(lo, j.index)) / dt;
    }
  }
  if (object) {
    set_free(ids_.box_qpos, ids_.box_dof, clip.object_pos, clip.object_quat);
    // A box lying on the floor starts at rest: only the robot can set it moving, and the physics
    // does that. The reference's finite difference would otherwise hand it whatever jump the clip
    // makes next (a generated clip's box that leaps 0.8 m from its start in one frame got 39 m/s
    // and flew 130 m).
    if (BoxLowestPoint(clip.object_pos.row(frame).transpose(), RowQuat(clip.object_quat, frame),
                       options_.box_size) < kBoxRestHeight) {
      for (int k = 0; k < 6; ++k) d->qvel[ids_.box_dof + k] = 0.0;
    }
  }
  d->time = frame / clip.fps;
  mj_forward(m, d);
  ClearStatus();
  status_ = CheckState("after SetState");
}

void Scene::SetBoxPose(const Eigen::Vector3d& pos, const Eigen::Quaterniond& quat) {
  if (!has_box()) Fail("{}: the scene has no box to place (with_box is false)", source_);
  mjData* d = data_.get();
  const Eigen::Quaterniond q = quat.normalized();
  const double values[7] = {pos.x(), pos.y(), pos.z(), q.w(), q.x(), q.y(), q.z()};
  mju_copy(d->qpos + ids_.box_qpos, values, 7);
  mju_zero(d->qvel + ids_.box_dof, 6);
  mj_forward(model_.get(), d);
}

SimStatus Scene::CheckState(const char* when) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  auto bad = [&](SimError e, const char* what, int i, double x) {
    return SimStatus{e, fmt::format("{} {}: {}[{}] = {} at t = {:.3f} s", when, ToString(e), what,
                                    i, x, d->time)};
  };
  for (int i = 0; i < m->nq; ++i) {
    if (!std::isfinite(d->qpos[i])) return bad(SimError::kNonFinite, "qpos", i, d->qpos[i]);
  }
  for (int i = 0; i < m->nv; ++i) {
    if (!std::isfinite(d->qvel[i])) return bad(SimError::kNonFinite, "qvel", i, d->qvel[i]);
    if (!std::isfinite(d->qacc[i])) return bad(SimError::kNonFinite, "qacc", i, d->qacc[i]);
  }
  for (int i = 0; i < m->nv; ++i) {
    if (std::abs(d->qvel[i]) > options_.max_qvel) {
      return bad(SimError::kExploding, "qvel", i, d->qvel[i]);
    }
    if (std::abs(d->qacc[i]) > options_.max_qacc) {
      return bad(SimError::kExploding, "qacc", i, d->qacc[i]);
    }
  }
  return {};
}

SimStatus Scene::PhysicsStep(const PdCommand& command) {
  if (!status_.ok()) return status_;
  status_ = CheckState("before step");
  if (!status_.ok()) return status_;
  mjModel* m = model_.get();
  mjData* d = data_.get();
  pd_.Apply(command, d);
  mj_step(m, d);
  const std::array<int, 3> now = {d->warning[mjWARN_BADQPOS].number,
                                  d->warning[mjWARN_BADQVEL].number,
                                  d->warning[mjWARN_BADQACC].number};
  if (now != bad_warnings_) {
    static constexpr const char* kWhat[3] = {"qpos", "qvel", "qacc"};
    for (size_t k = 0; k < 3; ++k) {
      if (now[k] != bad_warnings_[k]) {
        status_ = SimStatus{
            SimError::kMujocoReset,
            fmt::format("MuJoCo found a bad {} (dof {}) and reset the state at "
                        "t = {:.3f} s",
                        kWhat[k], d->warning[mjWARN_BADQPOS + static_cast<int>(k)].lastinfo,
                        d->time)};
        break;
      }
    }
    bad_warnings_ = now;
    return status_;
  }
  status_ = CheckState("after step");
  return status_;
}

StepResult Scene::Step(const PdCommand& command) {
  StepResult r;
  if (!status_.ok()) {
    r.status = status_;
    return r;
  }
  if (const std::string bad = ValidatePdCommand(command); !bad.empty()) {
    status_ = SimStatus{SimError::kBadCommand, "PD command: " + bad};
    r.status = status_;
    return r;
  }
  for (int k = 0; k < options_.decimation; ++k) {
    r.status = PhysicsStep(command);
    if (!r.status.ok()) break;
    ++r.physics_steps;
    r.saturated_max = std::max(r.saturated_max, pd_.last_saturated());
    if (has_box()) {
      const ContactSummary c = QueryContacts(*this);
      const int touching[4] = {c.left_hand_box, c.right_hand_box, c.left_foot_box,
                               c.right_foot_box};
      for (int i = 0; i < 4; ++i) r.box_touched[static_cast<size_t>(i)] |= touching[i] > 0;
    }
  }
  return r;
}

Eigen::Vector3d Scene::BodyPos(int body) const {
  return Eigen::Map<const Eigen::Vector3d>(data_->xpos + 3 * body);
}

Eigen::Quaterniond Scene::BodyQuat(int body) const {
  return motion::QuatFromWxyz(data_->xquat + 4 * body);
}

}  // namespace dart::sim
