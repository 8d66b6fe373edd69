// NetnsCluster: "hosts" for multi-host tests on one machine. Each host is a Linux network
// namespace with its own veth link (eth0, an address the test assigns, multicast off) to one
// bridge in the root namespace, which has an address too, so that the test process itself can
// join the bus. Names and the /24 subnet are unique per test process (ctest runs tests in
// parallel); the destructor kills whatever still runs inside the namespaces (by the pids that
// `ip netns pids` lists) and deletes the namespaces and the bridge, also when a test fails; the
// constructor removes what killed test processes left behind.
// Needs root: Available() says why not.
#pragma once

#include <fmt/format.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

namespace dart::test_support {

class NetnsCluster {
 public:
  struct Host {
    std::string name;       // the test's name for it ("head")
    std::string netns;      // the namespace
    std::string root_link;  // its veth end in the root namespace (down = link cut)
    std::string address;    // its IPv4 address
  };

  // Runs a shell command, returns its exit status; its output goes to stderr.
  static int Sh(const std::string& command) {
    const int rc = std::system(("(" + command + ") 1>&2").c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : 128;
  }
  static std::string Output(const std::string& command) {
    std::string out;
    if (FILE* pipe = popen(command.c_str(), "r")) {
      char buffer[256];
      while (fgets(buffer, sizeof(buffer), pipe) != nullptr) out += buffer;
      pclose(pipe);
    }
    return out;
  }

  // "" when namespaces can be made here, else why not.
  static std::string Available() {
    if (geteuid() != 0) return "not root: ip netns needs CAP_SYS_ADMIN";
    if (Sh("command -v ip >/dev/null") != 0) return "no `ip` (iproute2) on PATH";
    const std::string probe = fmt::format("dprobe{}", getpid());
    if (Sh("ip netns add " + probe) != 0) return "`ip netns add` is not permitted here";
    Sh("ip netns del " + probe);
    return "";
  }

  explicit NetnsCluster(const std::vector<std::string>& hosts) {
    RemoveStale();
    const int pid = static_cast<int>(getpid());
    tag_ = fmt::format("d{}", pid);
    subnet_ = fmt::format("10.{}.{}", 100 + (pid >> 8) % 128, pid & 255);
    bridge_ = tag_ + "br";
    ok_ = Sh(fmt::format("ip link add {0} type bridge && ip link set {0} up && "
                         "ip link set {0} multicast off && ip addr add {1}.254/24 dev {0}",
                         bridge_, subnet_)) == 0;
    for (size_t i = 0; ok_ && i < hosts.size(); ++i) {
      Host h{hosts[i], fmt::format("{}n{}", tag_, i), fmt::format("{}v{}", tag_, i),
             fmt::format("{}.{}", subnet_, i + 1)};
      const std::string peer = fmt::format("{}p{}", tag_, i);
      ok_ = Sh(fmt::format(
                "ip netns add {ns} && ip link add {root} type veth peer name {peer} && "
                "ip link set {peer} netns {ns} && ip link set {root} master {br} && "
                "ip link set {root} up multicast off && ip -n {ns} link set {peer} name eth0 && "
                "ip -n {ns} addr add {addr}/24 dev eth0 && "
                "ip -n {ns} link set eth0 up multicast off && ip -n {ns} link set lo up",
                fmt::arg("ns", h.netns), fmt::arg("root", h.root_link), fmt::arg("peer", peer),
                fmt::arg("br", bridge_), fmt::arg("addr", h.address))) == 0;
      hosts_.push_back(h);
    }
  }
  ~NetnsCluster() {
    for (const Host& h : hosts_) Remove(h.netns);
    Sh("ip link del " + bridge_ + " 2>/dev/null");
  }

  // What test processes killed before their cleanup (a ctest timeout) left: namespaces
  // d<pid>n<i> and bridges d<pid>br whose test process no longer exists.
  static void RemoveStale() {
    auto dead = [](const std::string& name, const std::string& suffix_start) {
      if (name.size() < 3 || name[0] != 'd') return false;
      const size_t end = name.find_first_not_of("0123456789", 1);
      if (end == 1 || end == std::string::npos ||
          name.compare(end, suffix_start.size(), suffix_start) != 0) {
        return false;
      }
      const int pid = std::stoi(name.substr(1, end - 1));
      return pid != getpid() && ::kill(pid, 0) != 0 && errno == ESRCH;
    };
    std::istringstream namespaces(Output("ip netns list 2>/dev/null"));
    for (std::string line; std::getline(namespaces, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (dead(name, "n")) Remove(name);
    }
    std::istringstream links(Output("ip -br link show type bridge 2>/dev/null"));
    for (std::string line; std::getline(links, line);) {
      const std::string name = line.substr(0, line.find(' '));
      if (dead(name, "br")) Sh("ip link del " + name + " 2>/dev/null");
    }
  }
  NetnsCluster(const NetnsCluster&) = delete;
  NetnsCluster& operator=(const NetnsCluster&) = delete;

  bool ok() const { return ok_; }
  const Host& host(const std::string& name) const {
    for (const Host& h : hosts_) {
      if (h.name == name) return h;
    }
    std::abort();
  }
  const std::vector<Host>& hosts() const { return hosts_; }
  std::string root_address() const { return subnet_ + ".254"; }

  // Kills what runs in a namespace (deleting it does not end its processes; only the pids that
  // `ip netns pids` lists) and deletes it.
  static void Remove(const std::string& netns) {
    std::istringstream pids(Output("ip netns pids " + netns + " 2>/dev/null"));
    for (int pid = 0; pids >> pid;) {
      if (pid > 1) ::kill(pid, SIGKILL);
    }
    Sh("ip netns del " + netns + " 2>/dev/null");
  }
  // Cuts (false) or restores (true) a host's link.
  bool SetLink(const std::string& name, bool up) {
    return Sh(fmt::format("ip link set {} {}", host(name).root_link, up ? "up" : "down")) == 0;
  }

 private:
  std::string tag_, subnet_, bridge_;
  std::vector<Host> hosts_;
  bool ok_ = false;
};

}  // namespace dart::test_support
