#include "server/http_door.h"

#include <httplib.h>
#include <openssl/ssl.h>

#include <algorithm>
#include <ctime>
#include <utility>
#include <vector>

#include "absl/strings/ascii.h"
#include "absl/strings/match.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"
#include "absl/strings/str_split.h"
#include "core/common/status_macros.h"
#include "server/forwarded_peer.h"
#include "server/http_connection_pool.h"
#include "server/https_credentials.h"
#include "server/log.h"
#include "server/prometheus_text.h"
#include "server/tls_credentials.h"
#include "server/viewer_files.h"

namespace sgplan::server {
namespace {

constexpr char kServicePath[] = "/sgplan.v1.ScenePlanner/";
constexpr char kViewerContentSecurityPolicy[] =
    "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' data: blob:; connect-src 'self'; "
    "base-uri 'none'; form-action 'none'; frame-ancestors 'none'";

struct HostPort {
  std::string host;
  int port = 0;
};

// "HOST:PORT" or "[V6]:PORT".
absl::StatusOr<HostPort> ParseListen(absl::string_view listen) {
  const size_t colon = listen.rfind(':');
  HostPort out;
  if (colon == absl::string_view::npos || colon == 0 || !absl::SimpleAtoi(listen.substr(colon + 1), &out.port) ||
      out.port < 0 || out.port > 65535) {
    return absl::InvalidArgumentError(absl::StrCat("--http-listen '", listen, "' is not HOST:PORT"));
  }
  out.host = std::string(listen.substr(0, colon));
  if (out.host.size() > 2 && out.host.front() == '[' && out.host.back() == ']') {
    out.host = out.host.substr(1, out.host.size() - 2);
  }
  return out;
}

void Answer(const HttpReply& reply, httplib::Response& res) {
  res.status = reply.status;
  res.set_content(reply.body, reply.content_type);
}

// cpp-httplib 0.11 compresses with brotli at its slowest quality whenever a client accepts it: 0.9 s for a 1 MB
// answer, e.g. a big scene's GetSceneMap to a browser. Such answers go as gzip instead (tens of milliseconds). The
// request is the server's own, parsed and not yet routed: the pre-routing handler only sees it as const.
void OfferGzipNotBrotli(const httplib::Request& req) {
  auto& headers = const_cast<httplib::Headers&>(req.headers);
  const auto accepted = headers.find("Accept-Encoding");
  if (accepted == headers.end()) return;
  std::vector<std::string> kept;
  for (absl::string_view coding : absl::StrSplit(accepted->second, ',')) {
    const absl::string_view name = absl::StripAsciiWhitespace(coding.substr(0, coding.find(';')));
    if (!absl::EqualsIgnoreCase(name, "br")) kept.emplace_back(absl::StripAsciiWhitespace(coding));
  }
  accepted->second = absl::StrJoin(kept, ", ");
}

// An HTTPS server whose handshakes use `credentials`: TLS 1.2 or later, no compression, no renegotiation.
std::unique_ptr<httplib::Server> MakeTlsServer(HttpsCredentials* credentials) {
  return std::make_unique<httplib::SSLServer>([credentials](SSL_CTX& context) {
    SSL_CTX_set_min_proto_version(&context, TLS1_2_VERSION);
    SSL_CTX_set_options(&context, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION);
    credentials->AttachTo(context);
    return true;
  });
}

}  // namespace

absl::Status HttpDoor::MakeServer() {
  const bool tls = !options_.tls_cert_file.empty() && !options_.tls_key_file.empty();
  if (!tls && !options_.allow_insecure_remote && !IsLoopbackAddress(options_.listen)) {
    return absl::InvalidArgumentError(absl::StrCat("refusing plaintext HTTP on non-loopback address ", options_.listen,
                                                   ": give --tls-cert and --tls-key, or --allow-insecure-remote"));
  }
  if (!tls && !options_.tls_client_ca_file.empty()) {
    return absl::InvalidArgumentError("--tls-client-ca needs --tls-cert and --tls-key");
  }
  if (!tls) {
    server_ = std::make_unique<httplib::Server>();
    return absl::OkStatus();
  }
  absl::StatusOr<std::shared_ptr<HttpsCredentials>> credentials = HttpsCredentials::Load(
      {options_.tls_cert_file, options_.tls_key_file, options_.tls_client_ca_file}, options_.tls_reload_interval);
  if (!credentials.ok()) {
    return absl::InvalidArgumentError(absl::StrCat("--http-listen: ", credentials.status().message()));
  }
  tls_credentials_ = *std::move(credentials);
  server_ = MakeTlsServer(tls_credentials_.get());
  if (!server_->is_valid()) {
    return absl::InvalidArgumentError(absl::StrCat("--http-listen: cannot set up TLS (", OpensslError(), ")"));
  }
  return absl::OkStatus();
}

HttpDoor::HttpDoor(const HttpDoorOptions& options, std::shared_ptr<grpc::Channel> service,
                   std::shared_ptr<TokenAuthenticatorSource> tokens, std::function<bool()> ready)
    : options_(options),
      api_(std::move(service), options.forwarding_secret),
      tokens_(std::move(tokens)),
      ready_(std::move(ready)) {}

absl::StatusOr<std::unique_ptr<HttpDoor>> HttpDoor::Start(const HttpDoorOptions& options,
                                                          std::shared_ptr<grpc::Channel> service,
                                                          std::shared_ptr<TokenAuthenticatorSource> tokens,
                                                          std::function<bool()> ready) {
  SGPLAN_ASSIGN_OR_RETURN(const HostPort where, ParseListen(options.listen));
  std::unique_ptr<HttpDoor> door(new HttpDoor(options, std::move(service), std::move(tokens), std::move(ready)));
  SGPLAN_RETURN_IF_ERROR(door->MakeServer());
  door->Route();
  httplib::Server& server = *door->server_;
  const size_t connections = options.max_connections;
  server.new_task_queue = [connections] { return new HttpConnectionPool(connections, connections); };
  server.set_payload_max_length(options.max_body_bytes);
  server.set_tcp_nodelay(true);  // an answer's headers and body go in two writes: no 40 ms wait for the ACK between
  const auto io = absl::ToChronoMilliseconds(options.io_timeout);
  server.set_read_timeout(io);
  server.set_write_timeout(io);
  server.set_keep_alive_timeout(std::max<time_t>(1, absl::ToInt64Seconds(options.io_timeout)));
  server.set_keep_alive_max_count(100);
  door->port_ = where.port == 0 ? server.bind_to_any_port(where.host) : where.port;
  if (door->port_ <= 0 || (where.port != 0 && !server.bind_to_port(where.host, where.port))) {
    return absl::UnavailableError(
        absl::StrCat("cannot listen on ", options.listen, " for HTTP: address in use or not available"));
  }
  door->thread_ = std::thread([&server] { server.listen_after_bind(); });
  return door;
}

HttpDoor::~HttpDoor() { Stop(); }

void HttpDoor::Stop() {
  if (server_ != nullptr) server_->stop();
  if (thread_.joinable()) thread_.join();
}

absl::Status HttpDoor::Authorize(absl::string_view resource, absl::string_view authorization, bool is_public) const {
  if (tokens_ == nullptr || is_public) return absl::OkStatus();
  return tokens_->Get()->Check(resource, authorization);
}

HttpCaller HttpDoor::CallerOf(const httplib::Request& req) {
  return HttpCaller{req.get_header_value("Authorization"), HttpClientPeer(req.remote_addr, req.remote_port)};
}

void HttpDoor::Route() {
  RouteRefusals();
  RouteHealthAndMetrics();
  RouteJsonApi();
  RouteViewer();
}

void HttpDoor::RouteRefusals() {
  httplib::Server& s = *server_;
  s.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    OfferGzipNotBrotli(req);
    if (!HttpConnectionPool::ServingOverflow()) return httplib::Server::HandlerResponse::Unhandled;
    Answer(ErrorReply(absl::UnavailableError("too many HTTP connections; retry later")), res);
    return httplib::Server::HandlerResponse::Handled;
  });
  // httplib's own refusals (413 for a body over the limit, 400 for a malformed request, 404) get a body saying so.
  s.set_error_handler([this](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string what = res.status == 413   ? absl::StrCat("the body is over ", options_.max_body_bytes, " bytes")
                             : res.status == 404 ? absl::StrCat("no resource ", req.method, " ", req.path)
                                                 : "malformed request";
    res.set_content(ErrorReply(absl::Status(res.status == 413   ? absl::StatusCode::kResourceExhausted
                                            : res.status == 404 ? absl::StatusCode::kNotFound
                                                                : absl::StatusCode::kInvalidArgument,
                                            what))
                        .body,
                    "application/json");
  });
}

void HttpDoor::RouteHealthAndMetrics() {
  httplib::Server& s = *server_;
  s.Get("/healthz", [this](const httplib::Request& req, httplib::Response& res) {
    const absl::Status allowed = Authorize("/healthz", req.get_header_value("Authorization"), options_.public_metrics);
    if (!allowed.ok()) return Answer(ErrorReply(allowed), res);
    res.set_content("ok\n", "text/plain");
  });
  s.Get("/readyz", [this](const httplib::Request& req, httplib::Response& res) {
    const absl::Status allowed = Authorize("/readyz", req.get_header_value("Authorization"), options_.public_metrics);
    if (!allowed.ok()) return Answer(ErrorReply(allowed), res);
    const bool ready = ready_ == nullptr || ready_();
    res.status = ready ? 200 : 503;
    res.set_content(ready ? "ready\n" : "not serving\n", "text/plain");
  });
  s.Get("/metrics", [this](const httplib::Request& req, httplib::Response& res) {
    const HttpCaller caller = CallerOf(req);
    const absl::Status allowed = Authorize("/metrics", caller.authorization, options_.public_metrics);
    if (!allowed.ok()) return Answer(ErrorReply(allowed), res);
    absl::StatusOr<sgplan::v1::ServerStats> stats = api_.Stats(caller, options_.call_timeout);
    if (!stats.ok()) return Answer(ErrorReply(stats.status()), res);
    res.set_content(PrometheusText(*stats), kPrometheusTextType);
  });
}

void HttpDoor::RouteJsonApi() {
  httplib::Server& s = *server_;
  // Plan as Server-Sent Events, streamed as the updates come (http_json_api.h).
  s.Post("/v1/Plan", [this](const httplib::Request& req, httplib::Response& res) {
    const HttpCaller caller = CallerOf(req);
    const absl::Status allowed = Authorize(absl::StrCat(kServicePath, "Plan"), caller.authorization, false);
    if (!allowed.ok()) return Answer(ErrorReply(allowed), res);
    res.set_header("Cache-Control", "no-cache");
    res.set_chunked_content_provider(
        "text/event-stream", [this, body = req.body, caller](size_t, httplib::DataSink& sink) {
          api_.PlanEvents(body, caller, options_.call_timeout,
                          [&sink](absl::string_view event) { return sink.write(event.data(), event.size()); });
          sink.done();
          return true;
        });
  });
  s.Post(R"(/v1/([A-Za-z]+))", [this](const httplib::Request& req, httplib::Response& res) {
    const std::string method = req.matches[1];
    if (!api_.Has(method)) {
      return Answer(ErrorReply(absl::NotFoundError(absl::StrCat("no unary method '", method, "' (POST /v1/<Method>)"))),
                    res);
    }
    const HttpCaller caller = CallerOf(req);
    const absl::Status allowed = Authorize(absl::StrCat(kServicePath, method), caller.authorization, false);
    if (!allowed.ok()) return Answer(ErrorReply(allowed), res);
    HttpClientWatch client(req);
    Answer(api_.Call(method, req.body, caller, options_.call_timeout, [&client] { return client.Gone(); }), res);
  });
}

void HttpDoor::RouteViewer() {
  httplib::Server& s = *server_;
  // Public: the page and its scripts hold nothing; every call they make carries the token the user gives.
  const auto serve = [](const EmbeddedFile* file, httplib::Response& res) {
    if (file == nullptr) {
      res.status = 404;  // the error handler writes the JSON body
      return;
    }
    // Nothing but this server: no script, style, image or connection from anywhere else.
    res.set_header("Content-Security-Policy", kViewerContentSecurityPolicy);
    res.set_header("X-Content-Type-Options", "nosniff");
    res.set_header("Cache-Control", "no-cache");
    res.set_content(file->bytes.data(), file->bytes.size(), std::string(ViewerContentType(file->name)));
  };
  s.Get("/", [serve](const httplib::Request&, httplib::Response& res) { serve(FindViewerFile("index.html"), res); });
  s.Get(R"(/viewer/([A-Za-z0-9_.-]+))", [serve](const httplib::Request& req, httplib::Response& res) {
    serve(FindViewerFile(req.matches[1].str()), res);
  });
}

}  // namespace sgplan::server
