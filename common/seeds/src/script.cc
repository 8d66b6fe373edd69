#include "script.h"

namespace dart::seeds {

Nominal MakeNominal(const robot::RobotModel& robot, const kinematics::WholeBodyIk& ik,
                    const GaitOptions& gait) {
  Nominal n;
  n.q0 = robot.DefaultQpos();
  n.com = ik.Com(n.q0);
  const Eigen::Vector3d l = ik.SitePosition(n.q0, kSole[kLeft]);
  const Eigen::Vector3d r = ik.SitePosition(n.q0, kSole[kRight]);
  n.com_offset = n.com.head<2>() - 0.5 * (l + r).head<2>();
  n.sole_z = 0.5 * (l.z() + r.z());
  n.width = gait.step_width > 0 ? gait.step_width : (l - r).head<2>().norm();
  for (int h = 0; h < 2; ++h) {
    const Eigen::Vector3d p = ik.SitePosition(n.q0, kPalm[h]);
    n.palm_rel[h] = Eigen::Vector3d(p.x() - n.com.x(), p.y() - n.com.y(), p.z());
    n.sole_q[h] = ik.SiteOrientation(n.q0, kSole[h]);
    n.palm_q[h] = ik.SiteOrientation(n.q0, kPalm[h]);
  }
  n.pelvis_rel = Eigen::Vector3d(n.q0[0] - n.com.x(), n.q0[1] - n.com.y(), n.q0[2]);
  n.robot_mass = robot.TotalMass();
  return n;
}

Gait NewGait(const ScriptContext& c, const Eigen::Vector2d& centre, double yaw) {
  Gait g(c.o.gait, centre, yaw, c.nominal.width, c.nominal.sole_z, c.nominal.com_offset);
  g.SaveInitialFeet();
  return g;
}

double HalfZ(const ScriptContext& c) { return 0.5 * c.box.size.z(); }

// Bending over the box: the CoM lowered, the ZMP leaning towards the toes and the pelvis
// pitched forward blend together to these values over [t, t + d].
void BendTo(Channels& ch, double t, double d, double crouch, double lean, double hinge) {
  ch.crouch.To(t, d, crouch);
  ch.lean.To(t, d, lean);
  ch.hinge.To(t, d, hinge);
}

void GraspPalms(const ScriptContext& c, Channels& ch) {
  const double y = 0.5 * c.box.size.y() + c.o.body.hand_offset;
  const double z = c.o.body.grasp_height - HalfZ(c);
  ch.palm_on_box[kLeft] = Eigen::Vector3d(0, y, z);
  ch.palm_on_box[kRight] = Eigen::Vector3d(0, -y, z);
}

PickUp BeginPickUp(const ScriptContext& c, Authored& a) {
  const auto& sc = c.o.script;
  PickUp p;
  p.box = Eigen::Vector2d(c.o.body.reach + sc.approach, 0.0);
  a.gait = NewGait(c, Eigen::Vector2d::Zero(), 0.0);
  Gait& g = *a.gait;
  g.Stand(sc.stand, "stand");
  if (sc.approach > 0) g.Walk(Eigen::Vector2d(sc.approach, 0), "approach");
  p.t_reach = g.t();
  g.Stand(sc.reach, "reach");
  g.Stand(sc.grip, "grip");
  p.t_lift = g.t();
  return p;
}

}  // namespace dart::seeds
