// A writer process for archive_kill_test: appends batches of elites to an archive until killed,
// printing "begin B" before batch B and "ack B" once its transaction has committed.
//
//   archive_kill_writer FILE FIRST_BATCH BATCHES BATCH_SIZE
#include <cstdio>
#include <cstdlib>
#include <string>

#include "archive_test_util.h"
#include "dart/archive/archive.h"

int main(int argc, char** argv) {
  if (argc != 5) {
    std::fprintf(stderr, "usage: %s FILE FIRST_BATCH BATCHES BATCH_SIZE\n", argv[0]);
    return 2;
  }
  const int first = std::atoi(argv[2]), batches = std::atoi(argv[3]), size = std::atoi(argv[4]);
  dart::archive::Archive archive = dart::archive::Archive::Open(argv[1]);
  for (int b = first; b < first + batches; ++b) {
    std::vector<dart::motion::Clip> clips;
    for (int i = 0; i < 2 * size; ++i)
      clips.push_back(dart::archive::testing::SmoothClip(300, b + 0.01 * i));
    std::vector<dart::archive::Entry> entries;
    for (int i = 0; i < size; ++i) {
      dart::archive::Entry e;
      e.result = dart::archive::testing::Result(dart::archive::testing::JobId(b, i));
      e.result.elite = true;
      e.result.bin = b * size + i;
      e.result.iteration = b;
      e.rollout = &clips[static_cast<size_t>(2 * i)];
      e.reference = &clips[static_cast<size_t>(2 * i + 1)];
      entries.push_back(e);
    }
    std::printf("begin %d\n", b);
    std::fflush(stdout);
    archive.InsertBatch(entries);
    std::printf("ack %d\n", b);
    std::fflush(stdout);
  }
  return 0;
}
