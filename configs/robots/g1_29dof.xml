<!--
  Unitree G1 29-DoF for MuJoCo 2.2.2: the robot of g1_29dof_robot.xml (sources, conventions and
  contact bits are described there) plus its keyframe "default", the knees-bent standing pose.

  Scenes that add free bodies (the box) include g1_29dof_robot.xml instead of this file and write
  their own keyframe: MuJoCo 2.2 rejects a keyframe whose qpos does not cover every joint
  ("key 0: invalid qpos size"). The pose is also in g1_29dof_robot.xml's <custom> numerics
  default_base_height and default_joint_pos.
-->
<mujoco model="g1_29dof">
  <include file="g1_29dof_robot.xml"/>

  <keyframe>
    <!-- Knees-bent standing pose (BeyondMimic / mjlab G1 default). -->
    <key name="default"
         qpos="0 0 0.7585 1 0 0 0
               -0.312 0 0 0.669 -0.363 0
               -0.312 0 0 0.669 -0.363 0
               0 0 0
               0.2 0.2 0 0.6 0 0 0
               0.2 -0.2 0 0.6 0 0 0"/>
  </keyframe>
</mujoco>
