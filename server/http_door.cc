#include "server/http_door.h"

#include <httplib.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/ssl.h>
#include <openssl/x509.h>
#include <sys/stat.h>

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
#include "absl/synchronization/mutex.h"
#include "core/common/status_macros.h"
#include "server/forwarded_peer.h"
#include "server/http_connection_pool.h"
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

using X509Ptr = std::unique_ptr<X509, decltype(&X509_free)>;
using KeyPtr = std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)>;
using BioPtr = std::unique_ptr<BIO, decltype(&BIO_free)>;
struct ChainFree {
  void operator()(STACK_OF(X509) * chain) const { sk_X509_pop_free(chain, X509_free); }
};
using ChainPtr = std::unique_ptr<STACK_OF(X509), ChainFree>;

// The newest OpenSSL error, for a message; clears the queue.
std::string OpensslError() {
  const unsigned long code = ERR_peek_last_error();
  char text[256] = "no detail";
  if (code != 0) ERR_error_string_n(code, text, sizeof(text));
  ERR_clear_error();
  return text;
}

// An encrypted key is refused rather than prompted for on the terminal.
int NoPassphrase(char*, int, int, void*) { return 0; }

// What tells a file's new content from its old: its identity, size and times.
struct FileStamp {
  bool exists = false;
  dev_t device = 0;
  ino_t inode = 0;
  off_t size = 0;
  timespec modified{}, changed{};

  static FileStamp Of(const std::string& path) {
    struct stat info {};
    if (stat(path.c_str(), &info) != 0) return FileStamp{};
    return FileStamp{true, info.st_dev, info.st_ino, info.st_size, info.st_mtim, info.st_ctim};
  }
  bool operator==(const FileStamp& o) const {
    return exists == o.exists && device == o.device && inode == o.inode && size == o.size &&
           modified.tv_sec == o.modified.tv_sec && modified.tv_nsec == o.modified.tv_nsec &&
           changed.tv_sec == o.changed.tv_sec && changed.tv_nsec == o.changed.tv_nsec;
  }
};

}  // namespace

// The HTTPS certificate chain and key, re-read when either file changes, so that new handshakes present a rotated
// certificate without a restart, as the gRPC port's file watcher does. A handshake looks at the files (stat) at
// most once a second; a new pair that does not load or match keeps the previous one in use and is logged once.
class HttpsKeyPair {
 public:
  // The pair now in the files; InvalidArgument naming them and what is wrong when it does not load.
  static absl::StatusOr<std::shared_ptr<HttpsKeyPair>> Load(const std::string& cert_file, const std::string& key_file) {
    std::shared_ptr<HttpsKeyPair> keys(new HttpsKeyPair(cert_file, key_file));
    absl::MutexLock lock(&keys->mutex_);
    keys->tried_ = keys->Stamps();
    SGPLAN_ASSIGN_OR_RETURN(std::shared_ptr<const Pair> pair, keys->ReadPair());
    keys->current_ = std::move(pair);
    return keys;
  }

  // SSL_CTX_set_cert_cb's callback (`keys` is the HttpsKeyPair): installs the current pair on a handshake.
  static int InstallOn(SSL* ssl, void* keys) {
    const std::shared_ptr<const Pair> pair = static_cast<HttpsKeyPair*>(keys)->Current();
    // The chain is copied and the certificate and key referenced: a reload may drop `pair` meanwhile.
    return SSL_use_cert_and_key(ssl, pair->leaf.get(), pair->key.get(), pair->chain.get(), /*override=*/1) == 1 ? 1 : 0;
  }

 private:
  struct Pair {
    X509Ptr leaf{nullptr, &X509_free};
    KeyPtr key{nullptr, &EVP_PKEY_free};
    ChainPtr chain;  // the certificates after the first, as SSL_CTX_use_certificate_chain_file reads them
  };
  static constexpr absl::Duration kLookInterval = absl::Seconds(1);

  HttpsKeyPair(std::string cert_file, std::string key_file)
      : cert_file_(std::move(cert_file)), key_file_(std::move(key_file)) {}

  std::pair<FileStamp, FileStamp> Stamps() const { return {FileStamp::Of(cert_file_), FileStamp::Of(key_file_)}; }

  absl::StatusOr<std::shared_ptr<const Pair>> ReadPair() const {
    auto pair = std::make_shared<Pair>();
    BioPtr certs(BIO_new_file(cert_file_.c_str(), "r"), &BIO_free);
    if (certs != nullptr) pair->leaf.reset(PEM_read_bio_X509(certs.get(), nullptr, &NoPassphrase, nullptr));
    if (pair->leaf == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("--tls-cert: '", cert_file_, "' holds no PEM certificate (", OpensslError(), ")"));
    }
    pair->chain.reset(sk_X509_new_null());
    while (X509* next = PEM_read_bio_X509(certs.get(), nullptr, &NoPassphrase, nullptr)) {
      sk_X509_push(pair->chain.get(), next);
    }
    ERR_clear_error();  // the end of the file
    BioPtr key(BIO_new_file(key_file_.c_str(), "r"), &BIO_free);
    if (key != nullptr) pair->key.reset(PEM_read_bio_PrivateKey(key.get(), nullptr, &NoPassphrase, nullptr));
    if (pair->key == nullptr) {
      return absl::InvalidArgumentError(
          absl::StrCat("--tls-key: '", key_file_, "' holds no unencrypted PEM private key (", OpensslError(), ")"));
    }
    if (X509_check_private_key(pair->leaf.get(), pair->key.get()) != 1) {
      ERR_clear_error();
      return absl::InvalidArgumentError(
          absl::StrCat("--tls-key: '", key_file_, "' is not the private key of --tls-cert '", cert_file_, "'"));
    }
    return pair;
  }

  // The pair in use, after re-reading the files when they changed since the last look.
  std::shared_ptr<const Pair> Current() ABSL_LOCKS_EXCLUDED(mutex_) {
    absl::MutexLock lock(&mutex_);
    const absl::Time now = absl::Now();
    if (now - last_look_ < kLookInterval) return current_;
    last_look_ = now;
    // Stamped before reading: a change made while the files are read is seen at the next look.
    const std::pair<FileStamp, FileStamp> stamps = Stamps();
    if (stamps == tried_) return current_;
    tried_ = stamps;
    absl::StatusOr<std::shared_ptr<const Pair>> next = ReadPair();
    if (!next.ok()) {
      Log(LogLevel::kWarning, "https certificate not reloaded",
          {{"error", std::string(next.status().message())}, {"kept", "the previous certificate and key"}});
      return current_;
    }
    current_ = *std::move(next);
    Log(LogLevel::kInfo, "https certificate reloaded", {{"cert", cert_file_}, {"key", key_file_}});
    return current_;
  }

  const std::string cert_file_, key_file_;
  absl::Mutex mutex_;
  std::shared_ptr<const Pair> current_ ABSL_GUARDED_BY(mutex_);
  std::pair<FileStamp, FileStamp> tried_ ABSL_GUARDED_BY(mutex_);  // the files' state last read, loaded or not
  absl::Time last_look_ ABSL_GUARDED_BY(mutex_) = absl::Now();
};

namespace {

// An HTTPS server presenting `keys`' current pair: TLS 1.2 or later, no compression, no renegotiation.
std::unique_ptr<httplib::Server> MakeTlsServer(HttpsKeyPair* keys) {
  return std::make_unique<httplib::SSLServer>([keys](SSL_CTX& context) {
    SSL_CTX_set_min_proto_version(&context, TLS1_2_VERSION);
    SSL_CTX_set_options(&context, SSL_OP_NO_COMPRESSION | SSL_OP_NO_RENEGOTIATION);
    SSL_CTX_set_cert_cb(&context, &HttpsKeyPair::InstallOn, keys);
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
  if (!tls) {
    server_ = std::make_unique<httplib::Server>();
    return absl::OkStatus();
  }
  absl::StatusOr<std::shared_ptr<HttpsKeyPair>> keys =
      HttpsKeyPair::Load(options_.tls_cert_file, options_.tls_key_file);
  if (!keys.ok()) return absl::InvalidArgumentError(absl::StrCat("--http-listen: ", keys.status().message()));
  tls_keys_ = *std::move(keys);
  server_ = MakeTlsServer(tls_keys_.get());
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
