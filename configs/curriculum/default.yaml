# The curriculum (docs/curriculum.md): zones of the goal grid by the distance d(b) from a bin's
# centre to the nearest elite's achieved goal, in normalised goal coordinates (every axis
# scaled to [0, 1] over its range), and the sampling weight of one bin in each zone:
#   refine    d <  delta_ref               (these bins of the target region are "covered")
#   explore   delta_ref <= d < delta_exp
#   frontier  d >= delta_exp
# P(bin) = w_zone / sum of w over all bins; a goal is drawn uniformly inside its bin.
delta_ref: 0.01      # pick_place: 0.08 m in x, 0.06 m in y; a lone elite covers ~38 of its 120,000 bins
delta_exp: 0.05      # 0.40 m in x, 0.30 m in y: ~900 explore bins around a lone elite
weights:
  refine: 0.1        # smaller than explore but never 0: elites keep being refined
  explore: 1.0       # the highest: growth happens at the edge of what is known
  frontier: 0.001    # a small mass on far, unsolved goals (see docs/curriculum.md for the share)
# Per-task overrides of any key above.
tasks:
  handoff:
    # 30 x 15 bins: one bin is 0.033 x 0.067 in normalised units, so delta_ref must exceed half
    # its diagonal (0.037) for an elite to cover its own bin: 0.05 is 3 cm of height, 1.5 cm of
    # distance; explore reaches 12 cm of height, 6 cm of distance.
    delta_ref: 0.05
    delta_exp: 0.2
