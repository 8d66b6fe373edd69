# The paper's Hierarchical Diffusion + RL baseline beside the main job (docs/pipeline.md, "The
# baseline"): default.yaml's task, seeds and generator, but the generator is trained once on the
# seed elites and its candidates are drawn over the whole goal space (configs/curriculum/
# uniform.yaml), one batch, no loop: as many evaluated candidates as default.yaml's loop (4 x 12).
# For the paper's comparison at its scale: --set loop.samples=120000 on paper.yaml's settings.
# docs/configuration.md documents every key.
run:
  name: pick_place_baseline
  dir: runs

task: pick_place

seeds:
  authored: true             # the task's default seed set (dart seeds make): kinematic seeds
  config: seeds/default.yaml
  files: []                  # more seeds: {file: F (under shared/), feasible: kinematic|dynamic}

loop:                        # one draw of as many candidates as default.yaml's loop evaluates (4 x 12)
  generations: 1
  iterations: 1
  samples: 48
  seed: 1

generator:
  config: generator/cpu.yaml  # as default.yaml: the cpu profile, pretrained 3,000 steps
  set:
    train.log_every: 20
    # 64 wide, as the main job was timed (docs/pipeline.md): cpu.yaml's 128 is kinematically
    # better on 100 goals (success 0.88 vs 0.66) but trains about 3x slower (9,000 steps: 35.8
    # minutes beside other work, 11.4 idle at 64; docs/generator.md).
    model.width: 64
  pretrain_steps: 3000
  steps_per_iteration: 0     # no retraining: the generator is trained once, on the seeds
  batch: 8
  max_frames: 500            # 10 s at 50 fps

curriculum: curriculum/uniform.yaml   # goals over the whole goal space, every bin alike

trainer:
  max_per_bin: 4
  generator_clips: reference  # as default.yaml (the pretraining on the seed elites' references)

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
