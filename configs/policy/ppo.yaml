# Stage 2 of the tracking policy's training: PPO fine-tuning with an asymmetric critic
# (`dart tracker train --stage ppo|both`, common/policy_train/ppo.h, docs/policy.md). Every key
# and its default; `--set ppo.KEY=VALUE` overrides one.
iterations: 100               # PPO iterations (--iterations)
envs: 16                      # environments (a clip and a start frame drawn uniformly)
steps: 24                     # steps per environment per iteration (BeyondMimic's)
max_episode_frames: 500       # 10 s at 50 fps
gamma: 0.99
lambda: 0.95                  # GAE
clip: 0.2                     # surrogate and value clipping
epochs: 5
minibatches: 4
lr: 0.00003                   # Adam, fixed (desired_kl 0): 3e-4 wrecked a distilled student
desired_kl: 0.0               # > 0: rsl_rl's adaptive rate (BeyondMimic 0.01); at std 0.1 it
                              # pinned lr at its 1e-5 floor at once (docs/policy.md)
value_coef: 1.0
entropy_coef: 0.005
max_grad_norm: 1.0
init_std: 0.1                 # action noise (units of the action scale) at the start
critic_hidden: [512, 256, 128]
critic_pretrain_iterations: 10   # the critic alone first, on the returns of the policy as it is
reward_leg_weight: 0.0        # > 0: + weight x exp(-mean leg-joint error^2 / sigma^2) per step,
reward_leg_sigma: 0.04        # the fitness's R_leg (rad) as a reward term
anchor_weight: 0.0            # > 0: + weight x mean (mu - mu_start)^2 in the actor's loss: the
                              # actor kept near the one the run started from (the distilled one)
box_mass_scale_min: 0.8       # randomisation per episode: the box's mass and friction scaled,
box_mass_scale_max: 1.2
box_friction_scale_min: 0.8
box_friction_scale_max: 1.2
foot_friction_min: 0.3        # the feet's friction drawn (mjlab's range); max 0: the model's own
foot_friction_max: 1.2
push_interval_s: 0.0          # > 0: a random pelvis velocity change this often
push_velocity: 0.5            # m/s, its largest horizontal component
threads: 2                    # physics workers (and torch threads)
seed: 1
start_sampling: uniform       # adaptive: BeyondMimic's, more starts in the 1 s bins where it fell
adaptive_alpha: 0.001         # the EMA's weight of each control step's falls (BeyondMimic's)
adaptive_uniform_ratio: 0.1   # the uniform share of the start weights
adaptive_bin_frames: 50       # frames per bin
start_first_frame_share: 0.0  # the share of starts at frame 0 of a clip (as the evaluator starts)
