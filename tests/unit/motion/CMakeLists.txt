dart_test(motion_test
  SOURCES npz_test.cc clip_io_test.cc lafan_csv_test.cc resample_test.cc
          forward_kinematics_test.cc bad_file_test.cc clip_stats_test.cc
          numpy_interop_test.cc features_test.cc mirror_test.cc smooth_test.cc
          ground_test.cc
  DEPS dart::motion dart::core PkgConfig::LIBZIP)
