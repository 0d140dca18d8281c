#include "server/server_runner.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <cstdlib>
#include <memory>
#include <thread>

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/grpcpp.h>
#include <grpcpp/health_check_service_interface.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"
#include "absl/time/time.h"
#include "core/common/status_macros.h"
#include "grpc/health/v1/health.pb.h"
#include "server/http_door.h"
#include "server/llm_service_state.h"
#include "server/log.h"
#include "server/random_ids.h"
#include "server/scene_planner_service.h"
#include "server/tls_credentials.h"

namespace sgplan::server {
namespace {

// SIGINT/SIGTERM (stop) and SIGHUP (re-read the token file) are blocked in every thread and taken
// synchronously by sigwait() in the serving thread: no handler runs at an arbitrary point (a semaphore
// released from a handler can deadlock against the waiter's own lock), and no other thread can be killed
// by the default action.
sigset_t HandledSignals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGHUP);
  return set;
}

// SIGHUP: the token file and SGPLAN_AUTH_TOKENS are read again; calls from now on are checked against the
// new set. A file that no longer parses keeps the old tokens in force (and says so in the log) rather than
// locking every client out or opening the server.
void ReloadTokens(const ServerConfig& config, TokenAuthenticatorSource* source) {
  if (source == nullptr) {
    Log(LogLevel::kWarning, "SIGHUP ignored", {{"reason", "no bearer tokens are configured"}});
    return;
  }
  absl::StatusOr<std::shared_ptr<const TokenAuthenticator>> next = MakeAuthenticator(config);
  if (next.ok() && *next == nullptr) next = absl::InvalidArgumentError("no token left");
  if (!next.ok()) {
    Log(LogLevel::kError, "tokens not reloaded",
        {{"error", std::string(next.status().message())}, {"kept", absl::StrCat(source->Get()->token_count())}});
    return;
  }
  source->Set(*next);
  Log(LogLevel::kInfo, "tokens reloaded", {{"tokens", absl::StrCat((*next)->token_count())}});
}

constexpr absl::Duration kShutdownGrace = absl::Milliseconds(1500);
// From the signal to the exit: the promised 2 s, less a margin for the log and the process's teardown.
constexpr absl::Duration kShutdownLimit = absl::Milliseconds(1850);

// Holds the 2 s promise against work that does not stop when told (every offloaded call's stop is raised at
// shutdown, but a call blocked where nothing polls would keep Wait() from returning): armed at the signal, it ends
// the process at kShutdownLimit, saying so, unless disarmed first — once every call has finished, what is left
// (the LLM cache's flush) has bounds of its own.
class ShutdownWatchdog {
 public:
  ShutdownWatchdog() = default;
  ~ShutdownWatchdog() { Disarm(); }
  ShutdownWatchdog(const ShutdownWatchdog&) = delete;
  ShutdownWatchdog& operator=(const ShutdownWatchdog&) = delete;

  void Arm() {
    thread_ = std::thread([this] {
      if (finished_.WaitForNotificationWithTimeout(kShutdownLimit)) return;
      Log(LogLevel::kError, "stopped with work still running",
          {{"limit_ms", absl::StrCat(absl::ToInt64Milliseconds(kShutdownLimit))},
           {"reason", "a call did not stop when told to; exiting without waiting for it"}});
      FlushLog(absl::Milliseconds(100));
      std::_Exit(0);
    });
  }
  void Disarm() {
    if (!thread_.joinable()) return;
    finished_.Notify();
    thread_.join();
  }

 private:
  absl::Notification finished_;
  std::thread thread_;
};

// The HTTP door when --http-listen is set (null otherwise), calling the service through an in-process channel.
absl::StatusOr<std::unique_ptr<HttpDoor>> StartHttpDoor(const ServerConfig& config, grpc::Server& server,
                                                        std::shared_ptr<TokenAuthenticatorSource> tokens,
                                                        const std::atomic<bool>& serving,
                                                        const std::string& forwarding_secret) {
  if (config.http_listen.empty()) return nullptr;
  HttpDoorOptions options;
  options.listen = config.http_listen;
  options.forwarding_secret = forwarding_secret;
  options.tls_cert_file = config.tls_cert_file;
  options.tls_key_file = config.tls_key_file;
  options.tls_client_ca_file = config.tls_client_ca_file;
  options.tls_reload_interval = absl::Seconds(config.tls_reload_interval_s);
  options.allow_insecure_remote = config.allow_insecure_remote;
  options.public_metrics = config.http_public_metrics;
  options.max_body_bytes = config.max_message_bytes;
  options.max_connections = config.http_max_connections;
  options.io_timeout = absl::Seconds(config.http_io_timeout_s);
  options.call_timeout = absl::Seconds(config.http_call_timeout_s);
  grpc::ChannelArguments args;
  args.SetMaxReceiveMessageSize(static_cast<int>(config.max_message_bytes));
  args.SetMaxSendMessageSize(static_cast<int>(config.max_message_bytes));
  SGPLAN_ASSIGN_OR_RETURN(std::unique_ptr<HttpDoor> door,
                          HttpDoor::Start(options, server.InProcessChannel(args), std::move(tokens),
                                          [&serving] { return serving.load(); }));
  Log(LogLevel::kInfo, "serving http",
      {{"listen", config.http_listen},
       {"port", absl::StrCat(door->port())},
       {"transport", config.tls_cert_file.empty()        ? "plaintext"
                     : config.tls_client_ca_file.empty() ? "tls"
                                                         : "mtls"}});
  return door;
}

}  // namespace

absl::Status RunServer(const ServerConfig& config) {
  // Before any thread exists, so that every thread inherits the mask (kept for the process's life: a signal
  // arriving during shutdown stays pending instead of killing the process mid-way).
  const sigset_t handled = HandledSignals();
  pthread_sigmask(SIG_BLOCK, &handled, nullptr);
  // The default health service answers grpc.health.v1.Health; linking the generated health
  // descriptors lets reflection describe it too.
  grpc::EnableDefaultHealthCheckService(true);
  (void)grpc::health::v1::HealthCheckRequest::descriptor();
  grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  // Transport and token checks come first: a refused configuration must not leave a half-started server.
  SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<const TokenAuthenticator> authenticator, MakeAuthenticator(config));
  std::shared_ptr<TokenAuthenticatorSource> tokens;
  if (authenticator != nullptr) tokens = std::make_shared<TokenAuthenticatorSource>(authenticator);
  SGPLAN_ASSIGN_OR_RETURN(const std::shared_ptr<grpc::ServerCredentials> credentials,
                          MakeServerCredentials(config, tokens));

  // The LLM side is built before listening so a bad cache setting stops the start, not a later call.
  std::unique_ptr<LlmServiceState> llm;
  std::string llm_summary = "none";  // for the log: no key, no cache password
  if (LlmEnabled(config)) {
    SGPLAN_ASSIGN_OR_RETURN(llm, LlmServiceState::Create(config.llm));
    llm_summary = absl::StrCat(config.llm.base_url, " model=", config.llm.model,
                               " key=", config.llm.api_key.empty() ? "none" : "set",
                               " cache=", llm->cache() != nullptr ? llm->cache()->Describe() : "none");
  }
  // Likewise the registry: replicas that cannot reach it would each answer only half of a workflow.
  SGPLAN_ASSIGN_OR_RETURN(std::unique_ptr<WorkflowRegistry> registry, OpenWorkflowRegistry(config.registry_url));
  const std::string registry_summary = registry != nullptr ? registry->Describe() : "none";
  ShutdownWatchdog watchdog;
  ScenePlannerService service(config, std::move(llm), std::move(registry));
  const std::string forwarding_secret = RandomHex128();
  service.TrustForwardedPeers(forwarding_secret);
  grpc::ServerBuilder builder;
  int selected_port = 0;
  builder.AddListeningPort(config.listen_address, credentials, &selected_port);
  // Without this a second server could bind the same port (SO_REUSEPORT) and split the traffic.
  builder.AddChannelArgument(GRPC_ARG_ALLOW_REUSEPORT, 0);
  builder.SetMaxReceiveMessageSize(static_cast<int>(config.max_message_bytes));
  builder.RegisterService(&service);
  std::unique_ptr<grpc::Server> server = builder.BuildAndStart();
  if (server == nullptr || selected_port == 0) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", config.listen_address, ": address in use or not available"));
  }
  server->GetHealthCheckService()->SetServingStatus(true);
  std::atomic<bool> serving{true};
  SGPLAN_ASSIGN_OR_RETURN(std::unique_ptr<HttpDoor> http,
                          StartHttpDoor(config, *server, tokens, serving, forwarding_secret));

  Log(LogLevel::kInfo, "serving",
      {{"listen", config.listen_address},
       {"port", absl::StrCat(selected_port)},
       {"data_roots", absl::StrJoin(config.data_roots, ":")},
       {"llm", llm_summary},
       {"registry", registry_summary},
       {"transport", config.tls_cert_file.empty()        ? "plaintext"
                     : config.tls_client_ca_file.empty() ? "tls"
                                                         : "mtls"},
       {"auth", authenticator == nullptr ? "none" : absl::StrCat(authenticator->token_count(), " tokens")}});
  int received = 0;
  while (sigwait(&handled, &received) == 0 && received == SIGHUP) ReloadTokens(config, tokens.get());

  Log(LogLevel::kInfo, "shutting down",
      {{"signal", received == SIGINT ? "SIGINT" : "SIGTERM"},
       {"grace_ms", absl::StrCat(absl::ToInt64Milliseconds(kShutdownGrace))}});
  watchdog.Arm();
  serving = false;
  server->GetHealthCheckService()->SetServingStatus(false);
  service.CancelAll();
  // After the cancellation: the door's Stop() waits for its connections, and an event stream ends with its plan.
  if (http != nullptr) http->Stop();
  server->Shutdown(absl::ToChronoTime(absl::Now() + kShutdownGrace));
  server->Wait();
  watchdog.Disarm();  // every call has finished: no work is left on the workers
  Log(LogLevel::kInfo, "stopped");
  return absl::OkStatus();
}

}  // namespace sgplan::server
