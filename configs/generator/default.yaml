# The motion generator (dart generator train / dart generate); docs/generator.md describes the
# model. Every key is optional: the values below are the defaults in
# common/generator/include/dart/generator/options.h.

# Where the network runs: cpu | cuda | auto (cuda when this libtorch has a CUDA device). Chosen
# once, when the generator is built or loaded.
device: cpu
# On the CPU: threads of training and sampling (0: OMP_NUM_THREADS when set, else the cores). The batch is cut into one
# shard per thread, each computed with single-threaded BLAS and torch ops (at the CPU profile's
# sizes 2x faster than both cores inside every product; docs/generator.md "Speed"). A trained
# checkpoint can change it (`--set threads=N`).
threads: 0

window:
  history: 10    # h: history frames each segment is conditioned on (its last one is t0)
  horizon: 40    # H: frames each segment predicts (50 fps: 0.8 s)
  remaining_goal: false  # also condition on what remains of a planar goal, in the anchor's heading frame

model:
  architecture: dual   # dual: dual-branch DiT1D (global + local stream) | flat: single stream
  width: 128           # token width (d_model); a multiple of heads
  heads: 4             # attention heads
  global_layers: 3     # dual: global-stream blocks (self-attention, MLP; AdaLN on time, goal, history)
  local_layers: 3      # dual: local-stream blocks (self-attention, cross-attention to the global stream, MLP)
  flat_layers: 6       # flat: blocks of the single stream
  mlp_ratio: 4.0       # MLP hidden width / token width
  dropout: 0.0         # dropout on the attention and MLP branches during training

diffusion:
  train_steps: 1000    # noise levels of the cosine schedule
  ddim_steps: 10       # deterministic DDIM steps at inference (the paper: 10)
  unmask_prob: 0.5     # structured partial unmasking: share of training windows partially revealed
  unmask_fraction: 0.3 # in such a window, share of future (frame, group) tokens noised less
  goal_drop_prob: 0.1  # classifier-free guidance: share of training windows without the goal
  guidance: 2.0        # CFG weight w: x0 = x0_uncond + w (x0_cond - x0_uncond); 0 = unconditional

train:
  steps: 20000         # optimiser steps
  batch: 64            # windows per step
  lr: 0.0002           # AdamW learning rate
  lr_schedule: constant  # constant | cosine: from lr down to lr_final_fraction * lr over the call's steps
  warmup_steps: 0      # linear warm-up of the learning rate over the first steps of a train call
  lr_final_fraction: 0.1  # cosine: the last step's lr / lr
  weight_decay: 0.0    # AdamW weight decay
  ema: 0.99            # decay of the EMA weights used for sampling
  window_stride: 4     # frames between the anchors of training windows
  seed: 1              # weights, batches and training noise
  log_every: 50        # one loss-curve point per this many steps (the mean over them)
  mirror: false        # also train on the left-right mirror image of every clip (goals mirrored in y)
  loss_weights: {}     # feature group -> weight of its dimensions in the loss (others 1), e.g. {object_pos: 4}

sample:
  max_frames: 1500     # length limit of a generated clip (frames, start frames included)
  length_factor: 0     # > 0: also at most this x the longest training clip (0: max_frames alone)
  stop: goal           # goal: stop once the goal is met | rest: at the end of the object's set-down
  goal_tolerance: 0.1  # goal: stop once |achieved goal - goal| <= this (task units, e.g. m)
  min_segments: 1      # goal: segments generated before the goal test applies
  rest_motion: 0.3     # rest: m the object must first have moved from its start
  rest_speed: 0.1      # rest: m/s below which the object is still
  rest_time: 0.5       # rest: s it must stay still; the clip is cut at the end of that rest
  rest_on_floor: true  # rest: the rest counts only within 3 cm of the object's start height
  smooth_sigma: 0.0    # Gaussian low-pass filter of the finished clip, in frames (0: none)
  ground: false        # contact clean-up after that: each frame's root moved so the lower sole is on the floor
  max_batch: 8         # windows per batched denoiser call (larger batches run in parts; CPU: 8, a GPU wants 64+)
