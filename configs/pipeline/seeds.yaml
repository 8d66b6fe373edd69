# The seeds of every task evaluated in one go (`dart seeds evaluate`). Every key is documented in
# docs/configuration.md; `dart seeds evaluate --set key=value` overrides one.
run:
  name: seeds              # runs/<name>/
  dir: runs                # relative to the working directory

robot:
  model: robots/g1_29dof.xml                     # under configs/
  check_urdf: reference/g1/unitree_g1_29dof_rev_1_0.urdf   # under shared/; "" skips the check

# Seed demonstrations imported into runs/<name>/seeds/ (resampled to 50 fps, FK filled).
seeds:
  - name: pick_place_omomo
    file: data/demos/omomo_sub3_largebox_003_g1.npz   # under shared/ (or an absolute path)
    task: pick_place
    # Optional overrides of the tracker's options (configs/trackers/<tracker>.yaml keys) for
    # this seed: the demo is tracked to the end from its own first frame (docs/control.md).
    tracker_options: {start_filtered: false}
  - name: walk_lafan1
    file: data/demos/lafan1_g1_walk2_subject1.csv
    task: none
    start_s: 0.0
    end_s: 10.0

# Kinematic seed demonstrations authored by dart::seeds (`dart seeds make`, docs/seeds.md): the
# default set of each task is made on first use into runs/<name>/seeds/<task>_NN.npz, checked
# (report/seeds_check.json) and evaluated like the imported seeds.
authored_seeds:
  tasks: [push, kick, handoff, pick_place]   # [] for none
  config: seeds/default.yaml                 # under configs/
  # Tracker option overrides per task, over the task's own (configs/tasks/<task>.yaml
  # tracker_options), e.g.  tracker_options: {kick: {filter: false}}
  tracker_options: {}

# Every seed is tracked in MuJoCo and scored (runs/<name>/rollouts/, report/eval_<seed>.json).
eval:
  tracker: wbc                      # a registered tracker: wbc (whole-body control), playback
  fitness: fitness/default.yaml     # under configs/

dds:
  domain: 0               # DART_DOMAIN overrides
  profile: loopback       # configs/dds/<profile>.xml
  discovery_s: 2.0        # how long the monitor listens before it records the graph
