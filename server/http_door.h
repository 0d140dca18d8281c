// The optional HTTP door of sgplan-server (--http-listen): GET /metrics (Prometheus text, prometheus_text.h),
// GET /healthz (the process answers) and /readyz (it serves gRPC), POST /v1/<Method> for every unary RPC in
// JSON (http_json_api.h), and the plan viewer's page at GET / (viewer_files.h). The same rules as the gRPC port:
// plaintext only on loopback unless allowed, TLS with the same certificate and key and, given a client CA, the same
// client certificates required of every connection (https_credentials.h; rotated files are picked up by new
// handshakes within the gRPC port's reload interval), the same bearer tokens (header `Authorization: Bearer …`;
// /metrics and the health paths need no token unless told otherwise). Bounded: the request body
// (413), the connections served and waiting (503 beyond), the time to read a request and write an answer, and each
// call's deadline.
#ifndef SGPLAN_SERVER_HTTP_DOOR_H_
#define SGPLAN_SERVER_HTTP_DOOR_H_

#include <cstddef>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include <grpcpp/grpcpp.h>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "server/auth_tokens.h"
#include "server/http_json_api.h"

namespace httplib {
class Server;
struct Request;
}  // namespace httplib

namespace sgplan::server {

class HttpsCredentials;

struct HttpDoorOptions {
  std::string listen;                       // HOST:PORT, [V6]:PORT; port 0 = any free port
  std::string tls_cert_file, tls_key_file;  // both set: HTTPS
  std::string tls_client_ca_file;           // set: HTTPS clients present a certificate this CA signed (mTLS)
  // On a handshake, the three files are looked at for a rotation at most this often (--tls-reload-interval-s).
  absl::Duration tls_reload_interval = absl::Seconds(60);
  std::string forwarding_secret;       // the service's (forwarded_peer.h): calls carry their client's address
  bool allow_insecure_remote = false;  // plaintext on a non-loopback address
  bool public_metrics = true;          // /metrics, /healthz and /readyz need no token
  size_t max_body_bytes = 64 << 20;
  size_t max_connections = 16;                       // served at once; as many more may wait
  absl::Duration call_timeout = absl::Seconds(300);  // each /v1 call's deadline
  absl::Duration io_timeout = absl::Seconds(10);     // reading a request, writing an answer
};

class HttpDoor {
 public:
  // Binds and serves on threads of its own. `service` is a channel to the service (in-process), `tokens` the
  // authenticator in force (null: none), `ready` whether the service is serving. InvalidArgument for plaintext on a
  // non-loopback address that is not allowed, a malformed address, or a certificate, key or client CA that does not
  // load (naming its flag); Unavailable when the address cannot be bound.
  static absl::StatusOr<std::unique_ptr<HttpDoor>> Start(const HttpDoorOptions& options,
                                                         std::shared_ptr<grpc::Channel> service,
                                                         std::shared_ptr<TokenAuthenticatorSource> tokens,
                                                         std::function<bool()> ready);
  ~HttpDoor();
  HttpDoor(const HttpDoor&) = delete;
  HttpDoor& operator=(const HttpDoor&) = delete;

  int port() const { return port_; }
  // Stops accepting, finishes the connections being served; idempotent.
  void Stop();

 private:
  HttpDoor(const HttpDoorOptions& options, std::shared_ptr<grpc::Channel> service,
           std::shared_ptr<TokenAuthenticatorSource> tokens, std::function<bool()> ready);
  // server_: plaintext, or TLS with the certificate files' current content (re-read when they change).
  absl::Status MakeServer();
  static HttpCaller CallerOf(const httplib::Request& req);
  void Route();
  void RouteRefusals();          // too many connections; httplib's own 400/404/413 with a JSON body
  void RouteHealthAndMetrics();  // /healthz, /readyz, /metrics
  void RouteJsonApi();           // POST /v1/Plan (events) and /v1/<Method>
  void RouteViewer();            // GET / and /viewer/<file>: the plan viewer (server/viewer/)
  // OK when `resource` needs no token or the request carries an accepted one.
  absl::Status Authorize(absl::string_view resource, absl::string_view authorization, bool is_public) const;

  const HttpDoorOptions options_;
  HttpJsonApi api_;
  std::shared_ptr<TokenAuthenticatorSource> tokens_;
  std::function<bool()> ready_;
  std::shared_ptr<HttpsCredentials> tls_credentials_;  // before server_: its handshakes use it until it is gone
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  int port_ = 0;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_HTTP_DOOR_H_
