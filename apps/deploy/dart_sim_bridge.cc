// dart-sim-bridge: `dart sim-bridge` as its own executable (apps/dart/cmd_deploy.cc).
#include "standalone.h"

int main(int argc, char** argv) { return dart::cli::RunStandalone("sim-bridge", argc, argv); }
