// dart-deploy: `dart deploy` as its own executable (for a robot's computer that needs only it):
// the same command (apps/dart/cmd_deploy.cc), its arguments after the program name.
#include "standalone.h"

int main(int argc, char** argv) { return dart::cli::RunStandalone("deploy", argc, argv); }
