# The motion generator sized for a workstation CPU (`dart generator train --config
# configs/generator/cpu.yaml`, `dart generator ablate --config ...`, issue 16): the small network
# of docs/generator.md, whose training fits the issue's 60-minute budget on the 2-core
# development machine. configs/generator/default.yaml stays the GPU-sized profile. Keys not
# given keep the defaults of options.h (default.yaml lists them all); docs/generator.md ("A
# generator on a CPU") has the measurements behind these values.

window:
  history: 10
  horizon: 40

model:
  architecture: dual
  width: 64
  heads: 4
  global_layers: 2
  local_layers: 2
  flat_layers: 4

train:
  # An estimate, not yet a measured whole run: 5,000 steps took 41 min on the idle 2-core
  # machine without allocator settings (issue 16), and the settings the generator commands now
  # apply cut a 100-step run by 18 % there (30.3 -> 24.9 s), so 6,000 steps come to about 40
  # min. Contended by two other builds, 500 steps took 346-448 s (docs/generator.md).
  steps: 6000
  batch: 16
  lr: 0.001

sample:
  max_frames: 1500
  # A Gaussian low-pass filter of the finished clip (frames): on a 500-step generator it
  # lengthened the time the wbc tracker follows a clip 3.5x (0.60 -> 2.09 s, docs/generator.md).
  smooth_sigma: 3
