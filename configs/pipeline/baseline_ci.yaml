# The paper's Hierarchical Diffusion + RL baseline at ci.yaml's size (docs/pipeline.md, "The
# baseline"): the same program and settings as ci.yaml, but the generator is trained once on the
# seed elites and its candidates are drawn over the whole goal space (configs/curriculum/
# uniform.yaml), one batch, no loop: as many evaluated candidates as ci.yaml's two iterations.
# docs/configuration.md documents every key.
run:
  name: ci_baseline
  dir: runs

task: kick

seeds:
  authored: true             # the task's default seed set (dart seeds make): kinematic seeds
  config: seeds/default.yaml

loop:                        # one draw of as many candidates as ci.yaml's loop evaluates (2 x 6)
  generations: 1
  iterations: 1
  samples: 12
  seed: 1

generator:
  config: generator/default.yaml
  set:                       # overrides of its keys: a tiny network that trains in seconds
    model.width: 32
    model.heads: 2
    model.global_layers: 1
    model.local_layers: 1
    train.batch: 8
    train.log_every: 5
    train.lr: 0.001
    diffusion.train_steps: 100
  pretrain_steps: 40
  steps_per_iteration: 0     # no retraining: the generator is trained once, on the seeds
  batch: 6                   # candidates generated together
  max_frames: 200            # 4 s at 50 fps

curriculum: curriculum/uniform.yaml   # goals over the whole goal space, every bin alike

trainer:
  max_per_bin: 4

eval:
  tracker: wbc
  evaluators: 1
  workers: 2

dispatcher:
  max_attempts: 3
  deadline_base_s: 120
  deadline_per_clip_s: 20
  ack_timeout_s: 30

dds:
  domain: 0                  # DART_DOMAIN overrides
  profile: loopback
