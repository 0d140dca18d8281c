// tests/deploy: drives scripts/cluster-up.sh / cluster-down.sh — N sgplan-server replicas behind nginx with
// Redis and the replay LLM on loopback — and exposes what they recorded in cluster.env to a test.
#ifndef SGPLAN_TESTS_DEPLOY_LOOPBACK_CLUSTER_H_
#define SGPLAN_TESTS_DEPLOY_LOOPBACK_CLUSTER_H_

#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>

namespace sgplan::testing {

class LoopbackCluster {
 public:
  LoopbackCluster() = default;
  ~LoopbackCluster();  // stops whatever is still running
  LoopbackCluster(const LoopbackCluster&) = delete;
  LoopbackCluster& operator=(const LoopbackCluster&) = delete;

  // Runs cluster-up.sh in a fresh temporary directory, tied to this process (--owner-pid) so nothing
  // outlives the test. False on failure; `error()` then has the script's output.
  // `llm_replies`: the replay LLM's recorded answers (cluster-up.sh --llm-replies), "" for its default.
  bool Start(int replicas = 2, const std::string& llm_replies = "");
  // Runs cluster-down.sh; false if it failed.
  bool Stop();
  // Restarts the cluster's Redis on its port and append-only file (cluster-redis-restart.sh); false if it failed.
  bool RestartRedis();
  // SIGKILLs replica `i` and waits (up to `timeout`) until every thread of it has exited, its port refuses
  // connections, and no connection to that port is left open, idle ones of nginx's included. A process dies some
  // time after the signal (a sanitizer build unmaps gigabytes first); until then its port accepts connections
  // that nothing answers, and nginx may send a call on an idle connection whose close it has not yet read.
  // False if any of that still holds after `timeout`.
  bool KillReplica(int i, std::chrono::milliseconds timeout = std::chrono::seconds(20));

  const std::string& error() const { return error_; }
  const std::string& dir() const { return dir_; }
  // A value from cluster.env, "" when absent.
  std::string Get(const std::string& key) const;
  std::string load_balancer() const { return Get("SGPLAN_CLUSTER_LB"); }
  // Replicas are numbered from 1, as in cluster.env.
  std::string replica_address(int i) const;
  pid_t replica_pid(int i) const;
  std::string replica_log(int i) const;
  std::string nginx_access_log() const { return Get("SGPLAN_CLUSTER_NGINX_ACCESS_LOG"); }
  // Every SGPLAN_CLUSTER_*_PID value.
  std::map<std::string, pid_t> pids() const;

 private:
  void ReadEnv();  // cluster.env into env_

  std::string dir_;
  std::map<std::string, std::string> env_;
  std::string error_;
  bool running_ = false;
};

// Running and not a zombie (a zombie has exited and closed its files; it waits to be reaped by its parent).
bool ProcessRunning(pid_t pid);

// The whole text of a file, "" when it cannot be read.
std::string ReadFileText(const std::string& path);

}  // namespace sgplan::testing

#endif  // SGPLAN_TESTS_DEPLOY_LOOPBACK_CLUSTER_H_
