dart_test(core_test SOURCES config_test.cc error_test.cc blas_check_test.cc progress_test.cc DEPS dart::core)
