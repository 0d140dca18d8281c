// tests/llm: a private redis-server on a free loopback port, in a temporary directory, without persistence
// (or, when asked, with its append-only file, as a deployment keeps the workflow registry); started by the test
// that needs it and stopped with it. Never a system service.
#ifndef SGPLAN_TESTS_LLM_REDIS_SERVER_PROCESS_H_
#define SGPLAN_TESTS_LLM_REDIS_SERVER_PROCESS_H_

#include <sys/types.h>

#include <string>

namespace sgplan::llm::testing {

class RedisServerProcess {
 public:
  // `append_only`: every write goes to the append-only file, which a Restart reads back.
  explicit RedisServerProcess(bool append_only = false) : append_only_(append_only) {}
  ~RedisServerProcess();
  RedisServerProcess(const RedisServerProcess&) = delete;
  RedisServerProcess& operator=(const RedisServerProcess&) = delete;

  // Starts /usr/bin/redis-server and waits until it answers PING; the error text on failure.
  bool Start(std::string* error);
  void Stop();
  // Stops it and starts it again on the same port, as a restarted Redis would be: empty, unless append-only.
  bool Restart(std::string* error);
  int port() const { return port_; }
  std::string url(int db = 0) const { return "redis://127.0.0.1:" + std::to_string(port_) + "/" + std::to_string(db); }

 private:
  bool Launch(int port);  // runs redis-server on `port` and waits for PING; false if it exits or stays silent

  const bool append_only_ = false;
  pid_t pid_ = -1;
  int port_ = 0;
  std::string dir_;
};

}  // namespace sgplan::llm::testing

#endif  // SGPLAN_TESTS_LLM_REDIS_SERVER_PROCESS_H_
