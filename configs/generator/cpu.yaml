# The motion generator sized for a workstation CPU (`dart generator train --config
# configs/generator/cpu.yaml`, `dart generator ablate --config ...`, issue 16): a network (128
# wide, 2 + 2 layers) whose training fits the issue's 60-minute budget on the 2-core
# development machine. configs/generator/default.yaml stays the GPU-sized profile. Keys not
# given keep the defaults of options.h (default.yaml lists them all); docs/generator.md ("A
# generator on a CPU") has the measurements behind these values.

window:
  history: 10
  horizon: 40
  # The goal left, in the anchor's heading frame, beside the goal (docs/generator.md, "The
  # remaining goal"): at 9,000 steps G.Err 0.281 -> 0.191 m, success 0.20 -> 0.55.
  remaining_goal: true

model:
  architecture: dual
  # 128 wide (4 heads of 32): on 100 novel pick-and-place goals success 0.66 -> 0.88, G.Err 0.165
  # -> 0.120 m, tracked to the end 0.86 -> 0.82 against 64 wide, 9,000 steps in 35.8 (contended)
  # training minutes (docs/generator.md, "A wider network").
  width: 128
  heads: 4
  global_layers: 2
  local_layers: 2
  flat_layers: 4

train:
  # Measured (docs/generator.md, "Speed"): uncontended, 1,500 steps on the four pick-and-place
  # seeds take 114 s at width 64 on the 2-core machine with the batch in shards on both cores
  # (`threads`; 213 s before); at width 128 9,000 steps took 35.8 minutes beside other work,
  # inside the issue's 60. A half-cosine
  # learning rate to 9,000 steps tracked 6 of 20 novel-goal clips to the end in physics against 2
  # of 20 at a constant 1e-3 (6,000 steps).
  steps: 9000
  batch: 16
  lr: 0.001
  lr_schedule: cosine
  # The left-right mirror image of every clip too (twice the windows, goals mirrored in y): with
  # the remaining goal, G.Err 0.191 -> 0.149 m on the rollouts, and on the kinematic seeds
  # (docs/generator.md, "The remaining goal, the kinematic seeds and mirroring").
  mirror: true

sample:
  max_frames: 1500
  # A clip also ends at 1.5 x the longest training clip (docs/generator.md, "Long clips" and the
  # protocol for the other tasks): the kick's clips, whose box never rests, tracked to the end
  # 0.10 -> 0.55 and the hand-off's reached their goal in physics (0.86 -> 0.15 m); on 100
  # pick-and-place goals tracked to the end 0.82 -> 0.86, success unchanged (0.66).
  length_factor: 1.5
  # A Gaussian low-pass filter of the finished clip (frames): on a 500-step generator it
  # lengthened the time the wbc tracker follows a clip 3.5x (0.60 -> 2.09 s, docs/generator.md).
  smooth_sigma: 3
  # End the clip once the box rests on the floor (the set-down) instead of at max_frames: with
  # the 9,000-step generator 7 of 20 clips ended at 6.3-9.6 s (the seeds: 6.1-7.6 s).
  stop: rest
