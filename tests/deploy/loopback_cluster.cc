#include "tests/deploy/loopback_cluster.h"

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "tests/support/server_process.h"

namespace sgplan::testing {
namespace {

const std::string kScripts = std::string(SGPLAN_SOURCE_DIR) + "/scripts";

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
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (ProcessRunning(pid)) {
    if (std::chrono::steady_clock::now() > give_up) {
      error_ = "replica " + std::to_string(i) + " (pid " + std::to_string(pid) + ") still runs after SIGKILL";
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
