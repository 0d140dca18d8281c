#include "tests/deploy/loopback_cluster.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <thread>

#include "tests/support/server_process.h"

namespace sgplan::testing {
namespace {

const std::string kScripts = std::string(SGPLAN_SOURCE_DIR) + "/scripts";

// Every thread of `pid` has exited. A multi-threaded process's leader shows as a zombie while its other threads
// still run their exit, and the process's files close only when the last of them is done.
bool AllThreadsExited(pid_t pid) {
  if (kill(pid, 0) != 0) return true;
  if (ProcessRunning(pid)) return false;
  std::error_code error;
  std::filesystem::directory_iterator tasks("/proc/" + std::to_string(pid) + "/task", error);
  if (error) return true;  // reaped meanwhile
  return std::distance(tasks, std::filesystem::directory_iterator()) <= 1;
}

// Nothing listens on 127.0.0.1:`port` any more.
bool PortRefuses(int port) {
  const int fd = socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool refused = connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof(address)) != 0;
  close(fd);
  return refused;
}

// Some socket of this network namespace is still connected to `port` (ESTABLISHED, or CLOSE_WAIT: the peer has
// closed, the owner, here nginx's idle upstream connection, has not noticed yet).
bool ConnectionsToPortRemain(int port) {
  for (const char* table : {"/proc/net/tcp", "/proc/net/tcp6"}) {
    std::ifstream in(table);
    std::string line;
    std::getline(in, line);  // the header
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state;
      fields >> slot >> local >> remote >> state;
      const size_t colon = remote.rfind(':');
      if (colon == std::string::npos) continue;
      const int remote_port = static_cast<int>(std::strtol(remote.c_str() + colon + 1, nullptr, 16));
      if (remote_port == port && (state == "01" || state == "08")) return true;
    }
  }
  return false;
}

}  // namespace

bool ProcessRunning(pid_t pid) {
  if (kill(pid, 0) != 0) return false;
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(stat, line);
  const size_t name_end = line.rfind(')');  // the state follows the parenthesised command name
  return name_end == std::string::npos || name_end + 2 >= line.size() || line[name_end + 2] != 'Z';
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

LoopbackCluster::~LoopbackCluster() {
  if (running_) Stop();
  if (!dir_.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
}

bool LoopbackCluster::Start(int replicas, const std::string& llm_replies) {
  char pattern[] = "/tmp/sgplan-cluster-test.XXXXXX";
  if (mkdtemp(pattern) == nullptr) {
    error_ = "mkdtemp failed";
    return false;
  }
  dir_ = pattern;
  std::string output;
  std::vector<std::string> argv = {"/bin/bash",   kScripts + "/cluster-up.sh", "--dir",     dir_,
                                   "--replicas",  std::to_string(replicas),    "--bin-dir", SGPLAN_BIN_DIR,
                                   "--owner-pid", std::to_string(getpid())};
  if (!llm_replies.empty()) {
    argv.push_back("--llm-replies");
    argv.push_back(llm_replies);
  }
  const int rc = RunCommand(argv, &output, std::chrono::seconds(90));
  running_ = true;  // even a failed start may have left processes for Stop() to end
  if (rc != 0) {
    error_ = "cluster-up.sh exited " + std::to_string(rc) + ":\n" + output;
    return false;
  }
  ReadEnv();
  if (load_balancer().empty()) {
    error_ = "cluster.env has no SGPLAN_CLUSTER_LB:\n" + output;
    return false;
  }
  return true;
}

void LoopbackCluster::ReadEnv() {
  std::istringstream lines(ReadFileText(dir_ + "/cluster.env"));
  for (std::string line; std::getline(lines, line);) {
    const size_t eq = line.find('=');
    if (eq != std::string::npos) env_[line.substr(0, eq)] = line.substr(eq + 1);
  }
}

bool LoopbackCluster::RestartRedis() {
  std::string output;
  const int rc =
      RunCommand({"/bin/bash", kScripts + "/cluster-redis-restart.sh", dir_}, &output, std::chrono::seconds(30));
  ReadEnv();
  if (rc != 0) error_ = "cluster-redis-restart.sh exited " + std::to_string(rc) + ":\n" + output;
  return rc == 0;
}

bool LoopbackCluster::KillReplica(int i, std::chrono::milliseconds timeout) {
  const pid_t pid = replica_pid(i);
  if (pid <= 0 || kill(pid, SIGKILL) != 0) {
    error_ = "replica " + std::to_string(i) + " (pid " + std::to_string(pid) + ") could not be killed";
    return false;
  }
  const std::string address = replica_address(i);
  const int port = std::atoi(address.substr(address.rfind(':') + 1).c_str());
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (!AllThreadsExited(pid) || !PortRefuses(port) || ConnectionsToPortRemain(port)) {
    if (std::chrono::steady_clock::now() > give_up) {
      error_ = "replica " + std::to_string(i) + " (pid " + std::to_string(pid) + ", " + address +
               ") still has a thread, its listening port or a connection " + std::to_string(timeout.count()) +
               " ms after SIGKILL";
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

bool LoopbackCluster::Stop() {
  if (!running_) return true;
  running_ = false;
  std::string output;
  const int rc = RunCommand({"/bin/bash", kScripts + "/cluster-down.sh", dir_}, &output, std::chrono::seconds(30));
  if (rc != 0) error_ = "cluster-down.sh exited " + std::to_string(rc) + ":\n" + output;
  return rc == 0;
}

std::string LoopbackCluster::Get(const std::string& key) const {
  const auto it = env_.find(key);
  return it == env_.end() ? "" : it->second;
}

std::string LoopbackCluster::replica_address(int i) const {
  return Get("SGPLAN_CLUSTER_REPLICA_" + std::to_string(i) + "_ADDR");
}

pid_t LoopbackCluster::replica_pid(int i) const {
  return static_cast<pid_t>(std::atoi(Get("SGPLAN_CLUSTER_REPLICA_" + std::to_string(i) + "_PID").c_str()));
}

std::string LoopbackCluster::replica_log(int i) const {
  return Get("SGPLAN_CLUSTER_REPLICA_" + std::to_string(i) + "_LOG");
}

std::map<std::string, pid_t> LoopbackCluster::pids() const {
  std::map<std::string, pid_t> result;
  for (const auto& [key, value] : env_) {
    if (key.size() > 4 && key.ends_with("_PID")) result[key] = static_cast<pid_t>(std::atoi(value.c_str()));
  }
  return result;
}

}  // namespace sgplan::testing
