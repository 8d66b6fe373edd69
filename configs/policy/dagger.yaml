# Stage 1 of the tracking policy's training: DAgger from the whole-body controller
# (`dart tracker train --stage dagger`, common/policy_train/dagger.h, docs/policy.md). Every key
# and its default; `--set KEY=VALUE` overrides one.
rounds: 10                    # DAgger rounds (--rounds)
episodes: 16                  # episodes per round: a clip and a start frame drawn uniformly
max_episode_frames: 250       # 5 s at 50 fps
beta_decay: 0.5               # the teacher executes with probability beta_decay^round
mixing: step                  # step: each control step drawn; episode: each whole episode
epochs: 20                    # passes over the aggregated dataset per round
batch: 256
lr: 0.001                     # Adam
max_samples: 200000           # the oldest samples leave past this
action_clip: 10.0             # labels clipped to +-this (units of action_scale)
hidden: [512, 256, 128]       # BeyondMimic's actor
observation: no_state_estimation   # beyondmimic | no_state_estimation | horizon
teacher: wbc
teacher_config: ""            # YAML of the teacher's options ("" = its defaults)
threads: 2                    # episode workers (and torch threads)
seed: 1
start_sampling: uniform       # adaptive: BeyondMimic's, more starts in the 1 s bins where it fell
adaptive_alpha: 0.2           # the EMA's weight of each round's falls (a step per round)
adaptive_uniform_ratio: 0.1   # the uniform share of the start weights
adaptive_bin_frames: 50       # frames per bin
start_first_frame_share: 0.0  # the share of starts at frame 0 of a clip (as the evaluator starts)
start_state: teacher          # teacher: the physics starts from the teacher's corrected start
                              # (wbc's filtered clip); reference: from the clip as given, as
                              # `dart eval --tracker policy` starts the student (raw mocap needs it)
