<!--
  Unitree G1, 29 actuated DoF (rev 1.0), written for MuJoCo 2.2.2 by the dart project.

  Sources (numbers only; no file was copied, no mesh is used), all in ../shared/reference/g1/:
    unitree_g1_29dof_rev_1_0.xml   Unitree's MJCF (BSD-3, LICENSE.unitree): body frames (pos/quat),
                                   inertials (pos, quat, mass, diaginertia) exactly as given,
                                   joint axes and ranges, site positions (imu_in_pelvis/torso).
                                   Its torso_link inertial already contains the fixed head_link
                                   and logo_link, its wrist_yaw_link inertial the fixed
                                   rubber hand (the URDF lists them as separate links).
    unitree_g1_29dof_rev_1_0.urdf  Unitree's URDF: effort/velocity limits, contact-sphere sole
                                   height (ankle_roll frame z = -0.035), shoulder cylinders.
    menagerie_g1_mjx.xml           MuJoCo Menagerie (BSD-3): primitive collision geoms (capsules,
                                   spheres, foot boxes), armature per motor class, palm sites.
    ../shared/docs/facts.md        motor classes: armature, effort, velocity limit (rad/s).
  Checked against the URDF by `dart robot check --urdf .../unitree_g1_29dof_rev_1_0.urdf`.
  Loaded by dart::robot::RobotModel through g1_29dof.xml (this file + keyframe "default").

  Conventions:
    - Joint order (qpos after the 7 free-joint values, dof, actuators): left leg (hip pitch, roll,
      yaw, knee, ankle pitch, roll), right leg, waist (yaw, roll, pitch), left arm (shoulder
      pitch, roll, yaw, elbow, wrist roll, pitch, yaw), right arm. = unitree_sdk2 motor 0..28.
    - Actuators are torque motors named like their joints, ctrlrange = +-effort (N m), gear 1.
      PD control is done by the caller (kp = armature w^2, kd = 2 zeta armature w, w = 2 pi 10,
      zeta = 2; see common/robot/joint_table.h).
    - Per-joint data MuJoCo 2.2 has no field for live in <custom>: numeric "velocity_limit"
      (rad/s, 29 values in joint order) and text "motor_class" (29 space-separated names).
      Texts "urdf_deviation.<joint>" name the fields where this model deliberately differs from
      the URDF (the reason is in the comment above each), so `dart robot check` reports them as
      declared, not as mismatches.
    - Contact bits: bit 0 (value 1) = environment, bit 1 (value 2) = robot.
        robot geoms     contype="2" conaffinity="1"  (robot-robot: 2&1 = 0, no self-collision)
        floor, objects  contype="1" conaffinity="3"  (collide with the robot and with each other)
      A scene that adds an object (the box) must give it contype="1" conaffinity="3".
    - Collision geoms are in group 3 (class "collision"); feet and hands use condim 4 and higher
      friction. Sites are in group 5.
    - This file has no keyframe, so that scenes can <include> it and add free bodies (a
      keyframe must cover every qpos). g1_29dof.xml = this file + keyframe "default"; the same
      pose is in the numerics default_base_height / default_joint_pos below.
    - Default pose: knees-bent standing pose (BeyondMimic/mjlab G1 default: hip pitch
      -0.312, knee 0.669, ankle pitch -0.363, shoulder pitch 0.2, shoulder roll +-0.2, elbow 0.6).
      Pelvis z = 0.7585 m, computed with mj_forward so the sole sites are at z = 0 (the pose
      pitches the feet by -0.006 rad: sole corners within 0.6 mm of the floor). Standing under
      PD the soft contacts settle the pelvis to about 0.752 m.
    - Total mass 33.341 kg (sum of the Unitree MJCF inertials; the URDF's links sum to the same).
      Every body has an explicit <inertial>; inertiafromgeom stays at its default (auto) so
      objects a scene adds can take their inertia from their geoms.
-->
<mujoco model="g1_29dof">
  <compiler angle="radian" autolimits="true"/>

  <option timestep="0.005" integrator="implicit" cone="elliptic"/>

  <default>
    <default class="g1">
      <geom contype="2" conaffinity="1" condim="3" group="3" rgba="0.2 0.6 0.2 0.5"/>
      <site group="5" rgba="1 0 0 1" size="0.01"/>
      <default class="collision">
        <geom type="capsule"/>
      </default>
      <!-- Sole: box bottom at z = -0.037 in the ankle_roll frame (URDF contact spheres reach
           -0.035); footprint x -0.055..0.125, y +-0.035 like the URDF contact points. -->
      <default class="foot">
        <geom type="box" pos="0.035 0 -0.029" size="0.09 0.035 0.008" condim="4"
              friction="1.0 0.02 0.0001" rgba="0.2 0.2 0.6 0.8"/>
      </default>
      <!-- Hand: a box with the rubber hand's inertia-equivalent size (URDF left_rubber_hand:
           mass 0.17, principal extents about 0.12 x 0.037 x 0.076 m), centred on its centre of
           mass; grippy (friction 1.5, torsional 0.03) so two hands can squeeze a box. -->
      <default class="hand">
        <geom type="box" pos="0.095 0 0.002" size="0.06 0.0185 0.038" condim="4"
              friction="1.5 0.03 0.0001" rgba="0.6 0.3 0.2 0.8"/>
      </default>

      <!-- Armature per motor class (facts.md). -->
      <default class="m5020">
        <joint armature="0.003609725"/>
      </default>
      <default class="m7520_14">
        <joint armature="0.01017752"/>
      </default>
      <default class="m7520_22">
        <joint armature="0.025101925"/>
      </default>
      <default class="m4010">
        <joint armature="0.00425"/>
      </default>
      <default class="m2x5020">
        <joint armature="0.00721945"/>
      </default>
    </default>
  </default>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="-140" elevation="-20"/>
  </visual>

  <asset>
    <texture name="groundplane" type="2d" builtin="checker" mark="edge" rgb1="0.2 0.3 0.4"
             rgb2="0.1 0.2 0.3" markrgb="0.8 0.8 0.8" width="300" height="300"/>
    <material name="groundplane" texture="groundplane" texuniform="true" texrepeat="5 5"
              reflectance="0.2"/>
  </asset>

  <worldbody>
    <light name="sun" pos="1 0 3.5" dir="0 0 -1" directional="true"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="groundplane" contype="1"
          conaffinity="3" condim="3" friction="1 0.005 0.0001"/>

    <body name="pelvis" pos="0 0 0.7585" childclass="g1">
      <inertial pos="0 0 -0.07605" quat="1 0 -0.000399148 0" mass="3.813"
                diaginertia="0.010549 0.0093089 0.0079184"/>
      <freejoint name="floating_base_joint"/>
      <geom name="pelvis_collision" class="collision" type="sphere" size="0.07" pos="0 0 -0.08"/>
      <site name="imu_in_pelvis" pos="0.04525 0 -0.08339"/>

      <!-- ===================== left leg ===================== -->
      <body name="left_hip_pitch_link" pos="0 0.064452 -0.1027">
        <inertial pos="0.002741 0.047791 -0.02606" quat="0.954862 0.293964 0.0302556 0.030122"
                  mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="left_hip_pitch_joint" class="m7520_14" axis="0 1 0" range="-2.5307 2.8798"/>
        <geom name="left_hip_pitch_collision" class="collision" size="0.045"
              fromto="0 0.02 -0.01 0 0.05 -0.03"/>
        <body name="left_hip_roll_link" pos="0 0.052 -0.030465" quat="0.996179 0 -0.0873386 0">
          <inertial pos="0.029812 -0.001045 -0.087934"
                    quat="0.977808 -1.97119e-05 0.205576 -0.0403793" mass="1.52"
                    diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="left_hip_roll_joint" class="m7520_22" axis="1 0 0" range="-0.5236 2.9671"/>
          <geom name="left_hip_collision" class="collision" size="0.06"
                fromto="0.02 0 0 0.02 0 -0.08"/>
          <body name="left_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 -0.010981 -0.15078" quat="0.600598 0.15832 0.223482 0.751181"
                      mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="left_hip_yaw_joint" class="m7520_14" axis="0 0 1" range="-2.7576 2.7576"/>
            <geom name="left_thigh_collision" class="collision" size="0.055"
                  fromto="0 0 -0.03 -0.06 0 -0.17"/>
            <body name="left_knee_link" pos="-0.078273 0.0021489 -0.17734"
                  quat="0.996179 0 0.0873386 0">
              <inertial pos="0.005457 0.003964 -0.12074"
                        quat="0.923418 -0.0327699 0.0158246 0.382067" mass="1.932"
                        diaginertia="0.0113804 0.0112778 0.00146458"/>
              <joint name="left_knee_joint" class="m7520_22" axis="0 1 0" range="-0.087267 2.8798"/>
              <geom name="left_shin_collision" class="collision" size="0.045"
                    fromto="0.01 0 0 0.01 0 -0.15"/>
              <geom name="left_linkage_brace_collision" class="collision" size="0.03"
                    fromto="0.01 0 -0.2 0.01 0 -0.28"/>
              <body name="left_ankle_pitch_link" pos="0 -9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" quat="0.603053 0.369225 0.369225 0.603053"
                          mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="left_ankle_pitch_joint" class="m2x5020" axis="0 1 0"
                       range="-0.87267 0.5236"/>
                <body name="left_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425"
                            quat="-0.000481092 0.728482 -0.000618967 0.685065" mass="0.608"
                            diaginertia="0.00167218 0.0016161 0.000217621"/>
                  <joint name="left_ankle_roll_joint" class="m2x5020" axis="1 0 0"
                         range="-0.2618 0.2618"/>
                  <geom name="left_foot_collision" class="foot"/>
                  <site name="left_foot" pos="0.035 0 -0.037"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ===================== right leg ===================== -->
      <body name="right_hip_pitch_link" pos="0 -0.064452 -0.1027">
        <inertial pos="0.002741 -0.047791 -0.02606" quat="0.954862 -0.293964 0.0302556 -0.030122"
                  mass="1.35" diaginertia="0.00181517 0.00153422 0.00116212"/>
        <joint name="right_hip_pitch_joint" class="m7520_14" axis="0 1 0" range="-2.5307 2.8798"/>
        <geom name="right_hip_pitch_collision" class="collision" size="0.045"
              fromto="0 -0.02 -0.01 0 -0.05 -0.03"/>
        <body name="right_hip_roll_link" pos="0 -0.052 -0.030465" quat="0.996179 0 -0.0873386 0">
          <inertial pos="0.029812 0.001045 -0.087934" quat="0.977808 1.97119e-05 0.205576 0.0403793"
                    mass="1.52" diaginertia="0.00254986 0.00241169 0.00148755"/>
          <joint name="right_hip_roll_joint" class="m7520_22" axis="1 0 0" range="-2.9671 0.5236"/>
          <geom name="right_hip_collision" class="collision" size="0.06"
                fromto="0.02 0 0 0.02 0 -0.08"/>
          <body name="right_hip_yaw_link" pos="0.025001 0 -0.12412">
            <inertial pos="-0.057709 0.010981 -0.15078" quat="0.751181 0.223482 0.15832 0.600598"
                      mass="1.702" diaginertia="0.00776166 0.00717575 0.00160139"/>
            <joint name="right_hip_yaw_joint" class="m7520_14" axis="0 0 1" range="-2.7576 2.7576"/>
            <geom name="right_thigh_collision" class="collision" size="0.055"
                  fromto="0 0 -0.03 -0.06 0 -0.17"/>
            <body name="right_knee_link" pos="-0.078273 -0.0021489 -0.17734"
                  quat="0.996179 0 0.0873386 0">
              <inertial pos="0.005457 -0.003964 -0.12074"
                        quat="0.923439 0.0345276 0.0116333 -0.382012" mass="1.932"
                        diaginertia="0.011374 0.0112843 0.00146452"/>
              <joint name="right_knee_joint" class="m7520_22" axis="0 1 0"
                     range="-0.087267 2.8798"/>
              <geom name="right_shin_collision" class="collision" size="0.045"
                    fromto="0.01 0 0 0.01 0 -0.15"/>
              <geom name="right_linkage_brace_collision" class="collision" size="0.03"
                    fromto="0.01 0 -0.2 0.01 0 -0.28"/>
              <body name="right_ankle_pitch_link" pos="0 9.4445e-05 -0.30001">
                <inertial pos="-0.007269 0 0.011137" quat="0.603053 0.369225 0.369225 0.603053"
                          mass="0.074" diaginertia="1.89e-05 1.40805e-05 6.9195e-06"/>
                <joint name="right_ankle_pitch_joint" class="m2x5020" axis="0 1 0"
                       range="-0.87267 0.5236"/>
                <body name="right_ankle_roll_link" pos="0 0 -0.017558">
                  <inertial pos="0.026505 0 -0.016425"
                            quat="0.000481092 0.728482 0.000618967 0.685065" mass="0.608"
                            diaginertia="0.00167218 0.0016161 0.000217621"/>
                  <joint name="right_ankle_roll_joint" class="m2x5020" axis="1 0 0"
                         range="-0.2618 0.2618"/>
                  <geom name="right_foot_collision" class="foot"/>
                  <site name="right_foot" pos="0.035 0 -0.037"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>

      <!-- ===================== waist and torso ===================== -->
      <body name="waist_yaw_link">
        <inertial pos="0.003494 0.000233 0.018034" quat="0.289697 0.591001 -0.337795 0.672821"
                  mass="0.214" diaginertia="0.000163531 0.000107714 0.000102205"/>
        <joint name="waist_yaw_joint" class="m7520_14" axis="0 0 1" range="-2.618 2.618"/>
        <body name="waist_roll_link" pos="-0.0039635 0 0.044">
          <inertial pos="0 2.3e-05 0" quat="0.5 0.5 -0.5 0.5" mass="0.086"
                    diaginertia="8.245e-06 7.079e-06 6.339e-06"/>
          <joint name="waist_roll_joint" class="m2x5020" axis="1 0 0" range="-0.52 0.52"/>
          <!-- torso_link's inertial includes the fixed head_link and logo_link of the URDF. -->
          <body name="torso_link">
            <inertial pos="0.00203158 0.000339683 0.184568"
                      quat="0.999803 -6.03319e-05 0.0198256 0.00131986" mass="7.818"
                      diaginertia="0.121847 0.109825 0.0273735"/>
            <joint name="waist_pitch_joint" class="m2x5020" axis="0 1 0" range="-0.52 0.52"/>
            <geom name="torso_collision" class="collision" size="0.09"
                  fromto="0.01 0 0.08 0.01 0 0.2"/>
            <geom name="head_collision" class="collision" type="sphere" size="0.06"
                  pos="0 0 0.43"/>
            <site name="imu_in_torso" pos="-0.03959 -0.00224 0.14792"/>

            <!-- ===================== left arm ===================== -->
            <body name="left_shoulder_pitch_link" pos="0.0039563 0.10022 0.24778"
                  quat="0.990264 0.139201 1.38722e-05 -9.86868e-05">
              <inertial pos="0 0.035892 -0.011628" quat="0.654152 0.0130458 -0.326267 0.68225"
                        mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="left_shoulder_pitch_joint" class="m5020" axis="0 1 0"
                     range="-3.0892 2.6704"/>
              <geom name="left_shoulder_pitch_collision" class="collision" size="0.03"
                    fromto="-0.025 0.04 -0.01 0.025 0.04 -0.01"/>
              <body name="left_shoulder_roll_link" pos="0 0.038 -0.013831"
                    quat="0.990268 -0.139172 0 0">
                <inertial pos="-0.000227 0.00727 -0.063243"
                          quat="0.701256 -0.0196223 -0.00710317 0.712604" mass="0.643"
                          diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="left_shoulder_roll_joint" class="m5020" axis="1 0 0"
                       range="-1.5882 2.2515"/>
                <geom name="left_shoulder_roll_collision" class="collision" size="0.03"
                      fromto="-0.004 0.006 -0.038 -0.004 0.006 -0.068"/>
                <body name="left_shoulder_yaw_link" pos="0 0.00624 -0.1032">
                  <inertial pos="0.010773 -0.002949 -0.072009"
                            quat="0.716879 -0.0964829 -0.0679942 0.687134" mass="0.734"
                            diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="left_shoulder_yaw_joint" class="m5020" axis="0 0 1"
                         range="-2.618 2.618"/>
                  <geom name="left_upper_arm_collision" class="collision" size="0.035"
                        fromto="0 0 -0.08 0 0 0.05"/>
                  <body name="left_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 0.004454 -0.010062"
                              quat="0.541765 0.636132 0.388821 0.388129" mass="0.6"
                              diaginertia="0.000443035 0.000421612 0.000259353"/>
                    <joint name="left_elbow_joint" class="m5020" axis="0 1 0"
                           range="-1.0472 2.0944"/>
                    <geom name="left_forearm_collision" class="collision" size="0.035"
                          fromto="-0.01 0 -0.01 0.08 0 -0.01"/>
                    <body name="left_wrist_roll_link" pos="0.1 0.00188791 -0.01">
                      <inertial pos="0.0171394 0.000537591 4.8864e-07"
                                quat="0.575338 0.411667 -0.574906 0.411094" mass="0.085445"
                                diaginertia="5.48211e-05 4.96646e-05 3.57798e-05"/>
                      <joint name="left_wrist_roll_joint" class="m5020" axis="1 0 0"
                             range="-1.97222 1.97222"/>
                      <geom name="left_wrist_roll_collision" class="collision" size="0.03"
                            fromto="0 0 0 0.03 0 0"/>
                      <body name="left_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 -0.00111685 -0.00111658"
                                  quat="0.249998 0.661363 0.293036 0.643608" mass="0.48405"
                                  diaginertia="0.000430353 0.000429873 0.000164648"/>
                        <joint name="left_wrist_pitch_joint" class="m4010" axis="0 1 0"
                               range="-1.61443 1.61443"/>
                        <geom name="left_wrist_collision" class="collision" size="0.035"
                              fromto="-0.01 0 0 0.06 0 0"/>
                        <!-- wrist_yaw_link's inertial includes the fixed left_rubber_hand. -->
                        <body name="left_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0708244 0.000191745 0.00161742"
                                    quat="0.510571 0.526295 0.468078 0.493188" mass="0.254576"
                                    diaginertia="0.000646113 0.000559993 0.000147566"/>
                          <joint name="left_wrist_yaw_joint" class="m4010" axis="0 0 1"
                                 range="-1.61443 1.61443"/>
                          <geom name="left_hand_collision" class="hand"/>
                          <site name="left_palm" pos="0.08 0 0"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>

            <!-- ===================== right arm ===================== -->
            <body name="right_shoulder_pitch_link" pos="0.0039563 -0.10021 0.24778"
                  quat="0.990264 -0.139201 1.38722e-05 9.86868e-05">
              <inertial pos="0 -0.035892 -0.011628" quat="0.68225 -0.326267 0.0130458 0.654152"
                        mass="0.718" diaginertia="0.000465864 0.000432842 0.000406394"/>
              <joint name="right_shoulder_pitch_joint" class="m5020" axis="0 1 0"
                     range="-3.0892 2.6704"/>
              <geom name="right_shoulder_pitch_collision" class="collision" size="0.03"
                    fromto="-0.025 -0.04 -0.01 0.025 -0.04 -0.01"/>
              <body name="right_shoulder_roll_link" pos="0 -0.038 -0.013831"
                    quat="0.990268 0.139172 0 0">
                <inertial pos="-0.000227 -0.00727 -0.063243"
                          quat="0.712604 -0.00710317 -0.0196223 0.701256" mass="0.643"
                          diaginertia="0.000691311 0.000618011 0.000388977"/>
                <joint name="right_shoulder_roll_joint" class="m5020" axis="1 0 0"
                       range="-2.2515 1.5882"/>
                <geom name="right_shoulder_roll_collision" class="collision" size="0.03"
                      fromto="-0.004 -0.006 -0.038 -0.004 -0.006 -0.068"/>
                <body name="right_shoulder_yaw_link" pos="0 -0.00624 -0.1032">
                  <inertial pos="0.010773 0.002949 -0.072009"
                            quat="0.687134 -0.0679942 -0.0964829 0.716879" mass="0.734"
                            diaginertia="0.00106187 0.00103217 0.000400661"/>
                  <joint name="right_shoulder_yaw_joint" class="m5020" axis="0 0 1"
                         range="-2.618 2.618"/>
                  <geom name="right_upper_arm_collision" class="collision" size="0.035"
                        fromto="0 0 -0.08 0 0 0.05"/>
                  <body name="right_elbow_link" pos="0.015783 0 -0.080518">
                    <inertial pos="0.064956 -0.004454 -0.010062"
                              quat="0.388129 0.388821 0.636132 0.541765" mass="0.6"
                              diaginertia="0.000443035 0.000421612 0.000259353"/>
                    <joint name="right_elbow_joint" class="m5020" axis="0 1 0"
                           range="-1.0472 2.0944"/>
                    <geom name="right_forearm_collision" class="collision" size="0.035"
                          fromto="-0.01 0 -0.01 0.08 0 -0.01"/>
                    <body name="right_wrist_roll_link" pos="0.1 -0.00188791 -0.01">
                      <inertial pos="0.0171394 -0.000537591 4.8864e-07"
                                quat="0.411667 0.575338 -0.411094 0.574906" mass="0.085445"
                                diaginertia="5.48211e-05 4.96646e-05 3.57798e-05"/>
                      <joint name="right_wrist_roll_joint" class="m5020" axis="1 0 0"
                             range="-1.97222 1.97222"/>
                      <geom name="right_wrist_roll_collision" class="collision" size="0.03"
                            fromto="0 0 0 0.03 0 0"/>
                      <body name="right_wrist_pitch_link" pos="0.038 0 0">
                        <inertial pos="0.0229999 0.00111685 -0.00111658"
                                  quat="0.643608 0.293036 0.661363 0.249998" mass="0.48405"
                                  diaginertia="0.000430353 0.000429873 0.000164648"/>
                        <joint name="right_wrist_pitch_joint" class="m4010" axis="0 1 0"
                               range="-1.61443 1.61443"/>
                        <geom name="right_wrist_collision" class="collision" size="0.035"
                              fromto="-0.01 0 0 0.06 0 0"/>
                        <!-- wrist_yaw_link's inertial includes the fixed right_rubber_hand. -->
                        <body name="right_wrist_yaw_link" pos="0.046 0 0">
                          <inertial pos="0.0708244 -0.000191745 0.00161742"
                                    quat="0.493188 0.468078 0.526295 0.510571" mass="0.254576"
                                    diaginertia="0.000646113 0.000559993 0.000147566"/>
                          <joint name="right_wrist_yaw_joint" class="m4010" axis="0 0 1"
                                 range="-1.61443 1.61443"/>
                          <geom name="right_hand_collision" class="hand"/>
                          <site name="right_palm" pos="0.08 0 0"/>
                        </body>
                      </body>
                    </body>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <motor name="left_hip_pitch_joint" joint="left_hip_pitch_joint" ctrlrange="-88 88"/>
    <motor name="left_hip_roll_joint" joint="left_hip_roll_joint" ctrlrange="-139 139"/>
    <motor name="left_hip_yaw_joint" joint="left_hip_yaw_joint" ctrlrange="-88 88"/>
    <motor name="left_knee_joint" joint="left_knee_joint" ctrlrange="-139 139"/>
    <motor name="left_ankle_pitch_joint" joint="left_ankle_pitch_joint" ctrlrange="-50 50"/>
    <motor name="left_ankle_roll_joint" joint="left_ankle_roll_joint" ctrlrange="-50 50"/>
    <motor name="right_hip_pitch_joint" joint="right_hip_pitch_joint" ctrlrange="-88 88"/>
    <motor name="right_hip_roll_joint" joint="right_hip_roll_joint" ctrlrange="-139 139"/>
    <motor name="right_hip_yaw_joint" joint="right_hip_yaw_joint" ctrlrange="-88 88"/>
    <motor name="right_knee_joint" joint="right_knee_joint" ctrlrange="-139 139"/>
    <motor name="right_ankle_pitch_joint" joint="right_ankle_pitch_joint" ctrlrange="-50 50"/>
    <motor name="right_ankle_roll_joint" joint="right_ankle_roll_joint" ctrlrange="-50 50"/>
    <motor name="waist_yaw_joint" joint="waist_yaw_joint" ctrlrange="-88 88"/>
    <motor name="waist_roll_joint" joint="waist_roll_joint" ctrlrange="-50 50"/>
    <motor name="waist_pitch_joint" joint="waist_pitch_joint" ctrlrange="-50 50"/>
    <motor name="left_shoulder_pitch_joint" joint="left_shoulder_pitch_joint" ctrlrange="-25 25"/>
    <motor name="left_shoulder_roll_joint" joint="left_shoulder_roll_joint" ctrlrange="-25 25"/>
    <motor name="left_shoulder_yaw_joint" joint="left_shoulder_yaw_joint" ctrlrange="-25 25"/>
    <motor name="left_elbow_joint" joint="left_elbow_joint" ctrlrange="-25 25"/>
    <motor name="left_wrist_roll_joint" joint="left_wrist_roll_joint" ctrlrange="-25 25"/>
    <motor name="left_wrist_pitch_joint" joint="left_wrist_pitch_joint" ctrlrange="-5 5"/>
    <motor name="left_wrist_yaw_joint" joint="left_wrist_yaw_joint" ctrlrange="-5 5"/>
    <motor name="right_shoulder_pitch_joint" joint="right_shoulder_pitch_joint"
           ctrlrange="-25 25"/>
    <motor name="right_shoulder_roll_joint" joint="right_shoulder_roll_joint" ctrlrange="-25 25"/>
    <motor name="right_shoulder_yaw_joint" joint="right_shoulder_yaw_joint" ctrlrange="-25 25"/>
    <motor name="right_elbow_joint" joint="right_elbow_joint" ctrlrange="-25 25"/>
    <motor name="right_wrist_roll_joint" joint="right_wrist_roll_joint" ctrlrange="-25 25"/>
    <motor name="right_wrist_pitch_joint" joint="right_wrist_pitch_joint" ctrlrange="-5 5"/>
    <motor name="right_wrist_yaw_joint" joint="right_wrist_yaw_joint" ctrlrange="-5 5"/>
  </actuator>

  <sensor>
    <gyro name="imu_pelvis_gyro" site="imu_in_pelvis"/>
    <accelerometer name="imu_pelvis_accel" site="imu_in_pelvis"/>
    <framequat name="imu_pelvis_quat" objtype="site" objname="imu_in_pelvis"/>
    <gyro name="imu_torso_gyro" site="imu_in_torso"/>
    <accelerometer name="imu_torso_accel" site="imu_in_torso"/>
    <framequat name="imu_torso_quat" objtype="site" objname="imu_in_torso"/>
  </sensor>

  <custom>
    <!-- Velocity limits (rad/s) per motor class of facts.md, joint order. -->
    <numeric name="velocity_limit" size="29"
             data="32 20 32 20 37 37
                   32 20 32 20 37 37
                   32 37 37
                   37 37 37 37 37 22 22
                   37 37 37 37 37 22 22"/>
    <!-- Default pose (keyframe "default" of g1_29dof.xml): pelvis height (m) and the 29 joint
         angles (rad) in joint order, for scenes that include this file and write their own
         keyframe. -->
    <numeric name="default_base_height" size="1" data="0.7585"/>
    <numeric name="default_joint_pos" size="29"
             data="-0.312 0 0 0.669 -0.363 0
                   -0.312 0 0 0.669 -0.363 0
                   0 0 0
                   0.2 0.2 0 0.6 0 0 0
                   0.2 -0.2 0 0.6 0 0 0"/>
    <text name="motor_class"
          data="7520-14 7520-22 7520-14 7520-22 2x5020 2x5020
                7520-14 7520-22 7520-14 7520-22 2x5020 2x5020
                7520-14 2x5020 2x5020
                5020 5020 5020 5020 5020 4010 4010
                5020 5020 5020 5020 5020 4010 4010"/>
    <!-- Ankles and waist roll/pitch are each driven by two 5020 motors through a linkage
         (class 2x5020). Unitree's URDF gives the serial-joint abstraction 35 N m / 30 rad/s;
         Unitree's MJCF, Menagerie and BeyondMimic use 50 N m, facts.md 50 N m / 37 rad/s.
         This model follows facts.md. -->
    <text name="urdf_deviation.left_ankle_pitch_joint" data="effort velocity"/>
    <text name="urdf_deviation.left_ankle_roll_joint" data="effort velocity"/>
    <text name="urdf_deviation.right_ankle_pitch_joint" data="effort velocity"/>
    <text name="urdf_deviation.right_ankle_roll_joint" data="effort velocity"/>
    <text name="urdf_deviation.waist_roll_joint" data="effort velocity"/>
    <text name="urdf_deviation.waist_pitch_joint" data="effort velocity"/>
  </custom>

</mujoco>
