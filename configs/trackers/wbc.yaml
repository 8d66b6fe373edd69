# The whole-body-control tracker (`dart eval --tracker wbc --tracker-config FILE`): every key
# with its default; docs/control.md explains each. Units: gains of the desired accelerations in
# 1/s^2 (kp) and 1/s (kd); lengths in m; forces in N.

# Balance: capture-point law for the horizontal CoM (cp_kp <= 0: CoM PD with com_kp, com_kd).
cp_kp: 12.0              # 1/s, capture-point error gain: ZMP = ZMP_ref + (1 + cp_kp/omega) (xi - xi_ref)
clamp_zmp: false         # true: clamp that ZMP into the contact polygon (shrunk by support_margin);
                         # false: the QP's contact limits decide (the LIP ZMP of a whole-body
                         # reference ignores angular momentum; clamping it made the CoM lag)
support_margin: 0.01     # m, the desired ZMP stays this far inside the contact polygon (clamp_zmp)
com_kp: 100.0            # horizontal CoM PD (only with cp_kp <= 0)
com_kd: 20.0
com_kp_z: 100.0          # vertical CoM PD
com_kd_z: 20.0
rot_kp: 200.0            # pelvis orientation PD
rot_kd: 28.0

# Desired accelerations (reference + feedback) are clipped: reference spikes must not become
# torques far beyond the limits.
max_linear_acc: 10.0     # m/s^2, base linear
max_angular_acc: 50.0    # rad/s^2, base angular
max_joint_acc: 200.0     # rad/s^2, per joint

# Task-space terms of the QP (weight 0: off), PD gains at the acceleration level.
com_weight: 10.0         # CoM acceleration from the balance law
torso_weight: 10.0       # torso orientation (rot_kp, rot_kd)
hand_weight: 1.0         # hands on their targets while holding the box
hand_kp: 400.0
hand_kd: 40.0
swing_weight: 10.0       # swing soles follow the reference's (shifted with the stance soles)
swing_kp: 400.0
swing_kd: 40.0
swing_rot_kp: 400.0
swing_rot_kd: 40.0
step_gain: 1.0           # swing-sole targets move by this x the capture-point error (stepping strategy)
max_step_adjust: 0.15    # m, at most

# Joint feedback: at the acceleration level (0: none) and by the motor PD (joint table gains).
joint_kp: 0.0
joint_kd: 0.0
kp_scale: 1.0            # x the joint table's kp (BeyondMimic gains)
kd_scale: 1.0            # x the joint table's kd (<= 1.5: explicit damping limit, docs/robot.md)
tau_limit: 1.0           # feed-forward torque limit, fraction of each joint's effort limit
feed_forward: true       # false: PD only (for comparison)
anchor_to_feet: true     # the reference CoM follows the actual stance soles (foot placement drift)
contact_fallback: true   # no reference stance sole on the floor: the soles on the floor in physics
                         # are the contacts (else the QP swings the arms to reach the base targets)

# Contacts: 4 sole corners per stance foot, each with a friction pyramid.
contact_height: 0.02     # m, a stance sole counts when its lowest corner is below this
unload_penalty: 1.0e-4   # per N^2: regulariser ((1 - load) / max(load, 0.05))^2 of a sole being unloaded
contact_damping: 20.0    # 1/s, stance soles: desired acceleration = -contact_damping x velocity
mu: 0.7                  # friction coefficient of the pyramids (floor and soles: 1.0)
edges: 4                 # pyramid edges per corner, inscribed in the cone
regularisation: 1.0e-6   # NNLS force regulariser, per N^2
dynamics_weight: 1.0e4   # per N^2: the base's equation of motion (large: all but hard)
min_normal: 0.0          # N, least normal force per corner
weight_xy: 1.0           # weights of the base acceleration error: horizontal,
weight_z: 1.0            # vertical,
weight_angular: 20.0     # angular (the pelvis orientation gives way last),
weight_joint: 0.01       # and of the joint accelerations (the base matters more for balance)

# Reference preparation.
acceleration_window: 0.1 # s, accelerations averaged over this centred window
acceleration_scale: 1.0  # x the reference accelerations in the inverse dynamics (0: ignore them)
stance_height: 0.03      # m, stance detection when the clip has no contact columns
stance_speed: 0.25       # m/s
load_ramp: 0.1           # s, a sole's load ramps in after touch-down and out before lift-off
hand_loads: true         # a held box's weight on the hands in the inverse dynamics
hand_forces: model       # model: a gripped box's weight + grip | measured: the hand-box contact forces of the last step (pushes)
grip_depth: 0.02         # m, holding hands are driven this far into the box
hand_anchor: reference   # reference: the hands' box places where the reference has the box, while it is off the floor | box: where it actually is | path: where the reference has it, always (pushes)
grip_force: 30.0         # N, each hand presses on the box while both touch it

# The dynamics filter corrects the reference before it is tracked (docs/filter.md); the rollout
# is scored against the reference as given.
filter: true
filter_config: filter/default.yaml   # under configs/ (or an absolute path)
start_filtered: true     # the physics starts from the filtered first frame (soles flat on the floor)
