# dart::policy_train: training the tracking policy (issue 21): DAgger from the whole-body
# controller (dagger.h), then PPO fine-tuning with an asymmetric critic (ppo.h). libtorch is
# private: only src/*.cc include it.
find_package(Torch REQUIRED)
dart_library(policy_train
  SOURCES src/dagger.cc src/ppo.cc src/ppo_envs.cc src/start_sampler.cc
  DEPS dart::core dart::motion dart::sim dart::policy dart::tracking
  PRIVATE_DEPS ${TORCH_LIBRARIES} fmt::fmt mujoco::mujoco)
