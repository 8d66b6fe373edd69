# The loop's services without DDS where they have a pure part (the evaluator's job evaluation in
# real MuJoCo, the archive keeper on a real SQLite file, the trainer's training set, the
# orchestrator's configuration and resume state), and over real DDS where the part is the wiring.
dart_test(evaluator_test SOURCES evaluator_test.cc DEPS dart::service_evaluator dart::wire
  dart::tracking TIMEOUT 300)
dart_test(archive_service_test SOURCES archive_service_test.cc
  DEPS dart::service_archive dart::wire TIMEOUT 120)
dart_test(trainer_test SOURCES trainer_test.cc DEPS dart::service_trainer dart::service_generator
  dart::service_evaluator dart::policy dart::sim dart::report
  TIMEOUT 300)
dart_test(orchestrator_test SOURCES orchestrator_test.cc DEPS dart::service_orchestrator
  TIMEOUT 120)
