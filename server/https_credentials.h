// The HTTP door's TLS credentials: the certificate chain and key it presents (--tls-cert/--tls-key) and, with
// --tls-client-ca, the CA that every client's certificate must chain to. As the gRPC port's file watcher does
// (tls_credentials.h), the files are re-read when they change, so that new handshakes use rotated files without a
// restart: a handshake looks at the files (stat) at most once per --tls-reload-interval-s, and a replacement that
// does not load, or a key that does not match its certificate, keeps the previous one in use and is logged once.
// TLS decides per connection, before any request is read: with a client CA no path is open to a client without a
// certificate, health and metrics included, as on the gRPC port.
#ifndef SGPLAN_SERVER_HTTPS_CREDENTIALS_H_
#define SGPLAN_SERVER_HTTPS_CREDENTIALS_H_

#include <openssl/ssl.h>

#include <memory>
#include <string>
#include <utility>

#include "absl/base/thread_annotations.h"
#include "absl/status/statusor.h"
#include "absl/synchronization/mutex.h"
#include "absl/time/time.h"

namespace sgplan::server {

// The newest OpenSSL error, for a message; clears the queue.
std::string OpensslError();

class HttpsCredentials {
 public:
  struct Files {
    std::string cert, key;  // PEM: the chain presented, leaf first, and its unencrypted private key
    std::string client_ca;  // PEM CA certificates; empty: no client certificate is asked for
  };

  // The credentials now in `files`, looked at again at most once per `look_interval`; InvalidArgument naming the
  // flag, the file and what is wrong when they do not load.
  static absl::StatusOr<std::shared_ptr<HttpsCredentials>> Load(Files files, absl::Duration look_interval);
  ~HttpsCredentials();
  HttpsCredentials(const HttpsCredentials&) = delete;
  HttpsCredentials& operator=(const HttpsCredentials&) = delete;

  // Makes every handshake of `context` use the credentials in force, requiring and verifying a client certificate
  // when there is a client CA. The credentials must outlive `context`.
  void AttachTo(SSL_CTX& context);

 private:
  struct Pair;      // a certificate chain and its key
  struct ClientCa;  // what verifies a client certificate, and the names asked for
  struct Seen;      // the files' state when last read, loaded or not

  HttpsCredentials(Files files, absl::Duration look_interval);
  // SSL_CTX_set_cert_cb's callback (`self` is the HttpsCredentials): installs the credentials on one handshake.
  static int OnHandshake(SSL* ssl, void* self);
  // The pair and client CA in use, after re-reading the files that changed since the last look.
  std::pair<std::shared_ptr<const Pair>, std::shared_ptr<const ClientCa>> Current() ABSL_LOCKS_EXCLUDED(mutex_);
  void ReloadChanged() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_);
  static absl::StatusOr<std::shared_ptr<const Pair>> ReadPair(const Files& files);
  static absl::StatusOr<std::shared_ptr<const ClientCa>> ReadClientCa(const std::string& file);

  const Files files_;
  const absl::Duration look_interval_;
  absl::Mutex mutex_;
  std::shared_ptr<const Pair> pair_ ABSL_GUARDED_BY(mutex_);
  std::shared_ptr<const ClientCa> client_ca_ ABSL_GUARDED_BY(mutex_);  // null without --tls-client-ca
  std::unique_ptr<Seen> seen_ ABSL_GUARDED_BY(mutex_);
  absl::Time last_look_ ABSL_GUARDED_BY(mutex_) = absl::Now();
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_HTTPS_CREDENTIALS_H_
