// A DDS domain id of this test process's own (as Fast DDS's own tests do), so parallel tests on
// one host never hear each other. No DDS dependency: tests that only hand the id to a `dart`
// process include this alone.
//
// A domain id taken from the process id alone collides now and then (ctest -j runs tests side by
// side, and 223 ids are few): two tests on one domain count each other's participants. So the id
// is reserved: the process holds an flock on /tmp/dart-test-domains/<id>.lock for its lifetime
// (the kernel drops it when the process ends, however it ends), starting its search at the id its
// process id gives and taking the next free one.
#pragma once

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <stdexcept>
#include <string>

namespace dart::dds::testing {

namespace detail {
inline int ReserveTestDomain() {
  constexpr int kFirst = 10, kCount = 223;  // ids 10..232 (Fast DDS takes 0..232)
  const std::string dir = "/tmp/dart-test-domains";
  ::mkdir(dir.c_str(), 0777);
  ::chmod(dir.c_str(), 0777);
  const int start = static_cast<int>(getpid() % kCount);
  for (int i = 0; i < kCount; ++i) {
    const int id = kFirst + (start + i) % kCount;
    const std::string path = dir + "/" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_RDONLY | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0) continue;  // (flock needs no write access: another user's file does too)
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return id;  // fd stays open: the id stays ours
    ::close(fd);
  }
  throw std::runtime_error("no free DDS domain id for this test: all of 10..232 are held in " +
                           dir);
}
}  // namespace detail

inline int TestDomain() {
  static const int domain = detail::ReserveTestDomain();
  return domain;
}

}  // namespace dart::dds::testing
