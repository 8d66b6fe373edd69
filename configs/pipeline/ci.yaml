# The few-minute loop the tests run (tests/e2e/run, the fault tests): kick from its four authored
# seeds with a tiny generator, one generation of two iterations of 6 candidates.
# docs/configuration.md documents every key; `dart run --set key=value` overrides one.
run:
  name: ci
  dir: runs

task: kick

seeds:
  authored: true             # the task's default seed set (dart seeds make): kinematic seeds
  config: seeds/default.yaml

loop:
  generations: 1
  iterations: 2              # per generation
  samples: 6                 # N_sampled: candidates per iteration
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
  steps_per_iteration: 10
  batch: 6                   # candidates generated together
  max_frames: 200            # 4 s at 50 fps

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
