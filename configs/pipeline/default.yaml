# The main job (`dart run`, README): the loop of Algorithm 1 on pick-and-place from the project's
# own four authored seeds, meant for about 15 minutes on 2 cores (measured: 25 min on a loaded
# 2-core machine, 608 s of CPU time; docs/pipeline.md). docs/configuration.md documents every key; `dart run --set key=value` overrides
# one.
run:
  name: pick_place
  dir: runs

task: pick_place

seeds:
  authored: true             # the task's default seed set (dart seeds make): kinematic seeds
  config: seeds/default.yaml
  files: []                  # more seeds: {file: F (under shared/), feasible: kinematic|dynamic}

loop:
  generations: 1
  iterations: 4              # per generation
  samples: 12                # N_sampled: candidates per iteration
  seed: 1

generator:
  config: generator/default.yaml
  set:                       # a small network for a CPU (docs/generator.md, "Speed")
    model.width: 64
    model.heads: 4
    model.global_layers: 2
    model.local_layers: 2
    train.batch: 16
    train.lr: 0.001
    train.log_every: 20
    sample.smooth_sigma: 3   # low-pass of each candidate: tracked 1.5-2.1 s on average, not 0.1-0.6 s (docs/pipeline.md)
  pretrain_steps: 300
  steps_per_iteration: 60
  batch: 8
  max_frames: 500            # 10 s at 50 fps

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
