# The main job (`dart run`, README): the loop of Algorithm 1 on pick-and-place from the project's
# own four authored seeds, meant for about 15 minutes on 2 cores (docs/pipeline.md, "The main
# job, timed"). docs/configuration.md documents every key; `dart run --set key=value` overrides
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
  # The cpu profile (issue 16: the remaining goal, mirroring, cosine lr; docs/generator.md), whose
  # clips survive physics: pretrained 3,000 steps, 10 of its first 12 candidates were tracked to
  # the end (docs/pipeline.md, "What the trainer learns from").
  config: generator/cpu.yaml
  set:
    train.log_every: 20
    # 64 wide, as the main job was timed (docs/pipeline.md): cpu.yaml's 128 is kinematically
    # better on 100 goals (success 0.88 vs 0.66) but trains about 3x slower (9,000 steps: 35.8
    # minutes beside other work, 11.4 idle at 64; docs/generator.md).
    model.width: 64
  pretrain_steps: 3000
  steps_per_iteration: 60
  batch: 8
  max_frames: 500            # 10 s at 50 fps

trainer:
  max_per_bin: 4
  # The references the elites were tracked from, not their rollouts: rollout-learnt clips fall
  # (docs/pipeline.md, "What the trainer learns from").
  generator_clips: reference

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
