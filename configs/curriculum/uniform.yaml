# The paper's Hierarchical Diffusion + RL baseline draws its goals over the whole goal space, not
# from a curriculum: the three zones weigh the same, so every bin of the grid is equally likely
# (P(bin) = 1 / bins) and a goal is uniform inside its bin. delta_ref and the per-task overrides
# are those of configs/curriculum/default.yaml, so that coverage (bins within delta_ref of an
# elite) is measured the same way as the loop's (configs/pipeline/baseline*.yaml use this file).
delta_ref: 0.01
delta_exp: 0.05
weights:
  refine: 1.0
  explore: 1.0
  frontier: 1.0
tasks:
  handoff:
    delta_ref: 0.05
    delta_exp: 0.2
