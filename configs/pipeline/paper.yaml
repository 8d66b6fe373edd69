# The paper's settings (Humanoid-DART, Sec. "Experiments": g = 4 generations of k = 10
# iterations, N_sampled = 3,000 candidates per iteration) for a workstation or a cluster: the
# full-size generator of configs/generator/default.yaml, evaluators on every host that joins the
# domain (`dart serve evaluator --config configs/pipeline/paper.yaml --index N` on each, with
# `--workers` = its cores). One task per run: the paper's four are
#   dart run -c configs/pipeline/paper.yaml --task push --set run.name=paper_push
# (and kick, handoff, pick_place: each its own run folder).
# docs/configuration.md documents every key; docs/topics.md the job protocol.
run:
  name: paper_pick_place
  dir: runs

task: pick_place

seeds:
  authored: true             # the task's default seed set: kinematically feasible seeds
  config: seeds/default.yaml
  files: []                  # the team's demonstrations: {file: F (under shared/), feasible: kinematic|dynamic}

loop:
  generations: 4             # g
  iterations: 10             # k, per generation
  samples: 3000              # N_sampled
  seed: 1

generator:
  config: generator/default.yaml   # the full-size network
  set:
    device: auto             # CUDA where this libtorch has a device
  pretrain_steps: 20000
  steps_per_iteration: 2000  # warm started from the last checkpoint
  batch: 64

trainer:
  max_per_bin: 8

eval:
  tracker: wbc
  evaluators: 1              # started by `dart run` itself; more join from other hosts
  workers: 0                 # 0 = this host's cores

dispatcher:
  max_attempts: 3
  deadline_base_s: 120
  deadline_per_clip_s: 20
  ack_timeout_s: 60

timeouts:
  training_s: 86400          # a 20,000-step pretraining on a CPU takes hours

dds:
  domain: 0                  # DART_DOMAIN overrides
  profile: default           # reachable from other hosts (docs/multi-host.md)
