# dart::policy: the tracking policy as it runs (issue 21): the actor observation in BeyondMimic's
# layout (observation.h) and the MLP actor with its normaliser and .npz checkpoint
# (mlp_policy.h), in Eigen: no libtorch at run time. The `policy` tracker (dart::tracking) wraps it.
dart_library(policy
  SOURCES src/observation.cc src/mlp_policy.cc
  DEPS dart::core dart::robot dart::motion dart::sim Eigen3::Eigen)
