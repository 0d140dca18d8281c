#include "tests/llm/redis_server_process.h"

#include <hiredis/hiredis.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "absl/time/clock.h"
#include "tests/support/loopback_port.h"

namespace sgplan::llm::testing {
namespace {

constexpr const char* kRedisServer = "/usr/bin/redis-server";

bool Pings(int port) {
  timeval timeout{0, 200000};
  redisContext* c = redisConnectWithTimeout("127.0.0.1", port, timeout);
  bool ok = false;
  if (c != nullptr && c->err == 0) {
    auto* reply = static_cast<redisReply*>(redisCommand(c, "PING"));
    ok = reply != nullptr && reply->type == REDIS_REPLY_STATUS;
    if (reply) freeReplyObject(reply);
  }
  if (c) redisFree(c);
  return ok;
}

}  // namespace

bool RedisServerProcess::Start(std::string* error) {
  if (access(kRedisServer, X_OK) != 0) {
    *error = std::string(kRedisServer) + " is missing: run scripts/install-deps.sh (package redis-server)";
    return false;
  }
  char dir_template[] = "/tmp/sgplan-redis-XXXXXX";
  if (mkdtemp(dir_template) == nullptr) {
    *error = "cannot create a temporary directory";
    return false;
  }
  dir_ = dir_template;
  for (int tries = 0; tries < 5; ++tries) {
    if (Launch(sgplan::testing::FreeLoopbackPort())) return true;
  }
  *error = "redis-server did not answer PING; see " + dir_ + "/redis.log";
  return false;
}

bool RedisServerProcess::Restart(std::string* error) {
  Stop();
  // The port was just released by our own server; retry a little in case the kernel still holds it.
  for (int tries = 0; tries < 20; ++tries) {
    if (Launch(port_)) return true;
    absl::SleepFor(absl::Milliseconds(50));
  }
  *error = "redis-server did not come back on port " + std::to_string(port_) + "; see " + dir_ + "/redis.log";
  return false;
}

bool RedisServerProcess::Launch(int port) {
  port_ = port;
  std::vector<std::string> args = {kRedisServer,
                                   "--port",
                                   std::to_string(port_),
                                   "--bind",
                                   "127.0.0.1",
                                   "--dir",
                                   dir_,
                                   "--save",
                                   "",
                                   "--appendonly",
                                   append_only_ ? "yes" : "no",
                                   "--appendfsync",
                                   "always",
                                   "--daemonize",
                                   "no",
                                   "--logfile",
                                   dir_ + "/redis.log"};
  // Built before fork: the child may make only async-signal-safe calls (no allocation; see server_process.cc).
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_ = fork();
  if (pid_ == 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // never outlive the test, even when it crashes
    execv(kRedisServer, argv.data());
    _exit(127);
  }
  for (int i = 0; i < 100; ++i) {
    if (Pings(port_)) return true;
    int status = 0;
    if (waitpid(pid_, &status, WNOHANG) == pid_) {
      pid_ = -1;
      return false;  // exited (port taken?)
    }
    absl::SleepFor(absl::Milliseconds(20));
  }
  Stop();
  return false;
}

void RedisServerProcess::Stop() {
  if (pid_ > 0) {
    kill(pid_, SIGTERM);
    int status = 0;
    for (int i = 0; i < 200 && waitpid(pid_, &status, WNOHANG) == 0; ++i) absl::SleepFor(absl::Milliseconds(10));
    if (waitpid(pid_, &status, WNOHANG) == 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, &status, 0);
    }
    pid_ = -1;
  }
}

RedisServerProcess::~RedisServerProcess() {
  Stop();
  if (!dir_.empty()) {
    std::error_code ignored;
    std::filesystem::remove_all(dir_, ignored);
  }
}

}  // namespace sgplan::llm::testing
