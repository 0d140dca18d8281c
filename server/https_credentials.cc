#include "server/https_credentials.h"

#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>
#include <sys/stat.h>

#include <ctime>
#include <utility>
#include <vector>

#include "absl/strings/str_cat.h"
#include "absl/types/span.h"
#include "core/common/status_macros.h"
#include "server/log.h"

namespace sgplan::server {
namespace {

using X509Ptr = std::unique_ptr<X509, decltype(&X509_free)>;
using KeyPtr = std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)>;
using BioPtr = std::unique_ptr<BIO, decltype(&BIO_free)>;
using StorePtr = std::unique_ptr<X509_STORE, decltype(&X509_STORE_free)>;
struct ChainFree {
  void operator()(STACK_OF(X509) * chain) const { sk_X509_pop_free(chain, X509_free); }
};
using ChainPtr = std::unique_ptr<STACK_OF(X509), ChainFree>;
struct NamesFree {
  void operator()(STACK_OF(X509_NAME) * names) const { sk_X509_NAME_pop_free(names, X509_NAME_free); }
};
using NamesPtr = std::unique_ptr<STACK_OF(X509_NAME), NamesFree>;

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
  bool operator!=(const FileStamp& o) const { return !(*this == o); }
};

// After a change to a part's files: `next` replaces *current when it loaded; otherwise *current stays in use and
// the log says why. The log lines are "https <what> reloaded" and "https <what> not reloaded".
template <typename T>
void Replace(absl::StatusOr<std::shared_ptr<const T>> next, std::shared_ptr<const T>* current, absl::string_view what,
             absl::string_view kept, absl::Span<const LogField> files) {
  if (!next.ok()) {
    Log(LogLevel::kWarning, absl::StrCat("https ", what, " not reloaded"),
        {{"error", std::string(next.status().message())}, {"kept", std::string(kept)}});
    return;
  }
  *current = *std::move(next);
  Log(LogLevel::kInfo, absl::StrCat("https ", what, " reloaded"), files);
}

}  // namespace

std::string OpensslError() {
  const unsigned long code = ERR_peek_last_error();
  char text[256] = "no detail";
  if (code != 0) ERR_error_string_n(code, text, sizeof(text));
  ERR_clear_error();
  return text;
}

struct HttpsCredentials::Pair {
  X509Ptr leaf{nullptr, &X509_free};
  KeyPtr key{nullptr, &EVP_PKEY_free};
  ChainPtr chain;  // the certificates after the first, as SSL_CTX_use_certificate_chain_file reads them
};

struct HttpsCredentials::ClientCa {
  StorePtr store{nullptr, &X509_STORE_free};  // every certificate of the file, each a trust anchor
  NamesPtr names;                             // their subjects, sent in the certificate request
};

struct HttpsCredentials::Seen {
  FileStamp cert, key, client_ca;
};

HttpsCredentials::HttpsCredentials(Files files, absl::Duration look_interval)
    : files_(std::move(files)), look_interval_(look_interval) {}

HttpsCredentials::~HttpsCredentials() = default;

absl::StatusOr<std::shared_ptr<HttpsCredentials>> HttpsCredentials::Load(Files files, absl::Duration look_interval) {
  std::shared_ptr<HttpsCredentials> credentials(new HttpsCredentials(std::move(files), look_interval));
  const Files& paths = credentials->files_;
  absl::MutexLock lock(&credentials->mutex_);
  // Stamped before reading: a change made while the files are read is seen at the next look.
  credentials->seen_.reset(
      new Seen{FileStamp::Of(paths.cert), FileStamp::Of(paths.key), FileStamp::Of(paths.client_ca)});
  SGPLAN_ASSIGN_OR_RETURN(credentials->pair_, ReadPair(paths));
  if (!paths.client_ca.empty()) {
    SGPLAN_ASSIGN_OR_RETURN(credentials->client_ca_, ReadClientCa(paths.client_ca));
  }
  return credentials;
}

void HttpsCredentials::AttachTo(SSL_CTX& context) {
  SSL_CTX_set_cert_cb(&context, &HttpsCredentials::OnHandshake, this);
  if (files_.client_ca.empty()) return;
  SSL_CTX_set_verify(&context, SSL_VERIFY_PEER | SSL_VERIFY_FAIL_IF_NO_PEER_CERT, nullptr);
  // Every connection a full handshake: a resumed session skips the client certificate, so it would outlive a CA
  // rotated out, and OpenSSL fails a TLS 1.2 resumption that verifies peers without a session id context.
  SSL_CTX_set_session_cache_mode(&context, SSL_SESS_CACHE_OFF);
  SSL_CTX_set_options(&context, SSL_OP_NO_TICKET);
  SSL_CTX_set_num_tickets(&context, 0);
}

int HttpsCredentials::OnHandshake(SSL* ssl, void* self) {
  const auto [pair, client_ca] = static_cast<HttpsCredentials*>(self)->Current();
  // The chain is copied and the certificate, key and store referenced: a reload may drop them meanwhile.
  if (SSL_use_cert_and_key(ssl, pair->leaf.get(), pair->key.get(), pair->chain.get(), /*override=*/1) != 1) return 0;
  if (client_ca == nullptr) return 1;
  STACK_OF(X509_NAME)* names = SSL_dup_CA_list(client_ca->names.get());
  if (names == nullptr) return 0;
  SSL_set_client_CA_list(ssl, names);  // takes `names`
  return SSL_set1_verify_cert_store(ssl, client_ca->store.get()) == 1 ? 1 : 0;
}

std::pair<std::shared_ptr<const HttpsCredentials::Pair>, std::shared_ptr<const HttpsCredentials::ClientCa>>
HttpsCredentials::Current() {
  absl::MutexLock lock(&mutex_);
  const absl::Time now = absl::Now();
  if (now - last_look_ >= look_interval_) {
    last_look_ = now;
    ReloadChanged();
  }
  return {pair_, client_ca_};
}

void HttpsCredentials::ReloadChanged() {
  // As at the load, stamped before reading.
  const Seen now{FileStamp::Of(files_.cert), FileStamp::Of(files_.key), FileStamp::Of(files_.client_ca)};
  if (now.cert != seen_->cert || now.key != seen_->key) {
    Replace(ReadPair(files_), &pair_, "certificate", "the previous certificate and key",
            {{"cert", files_.cert}, {"key", files_.key}});
  }
  if (client_ca_ != nullptr && now.client_ca != seen_->client_ca) {
    Replace(ReadClientCa(files_.client_ca), &client_ca_, "client CA", "the previous client CA",
            {{"client_ca", files_.client_ca}});
  }
  *seen_ = now;
}

absl::StatusOr<std::shared_ptr<const HttpsCredentials::Pair>> HttpsCredentials::ReadPair(const Files& files) {
  auto pair = std::make_shared<Pair>();
  BioPtr certs(BIO_new_file(files.cert.c_str(), "r"), &BIO_free);
  if (certs != nullptr) pair->leaf.reset(PEM_read_bio_X509(certs.get(), nullptr, &NoPassphrase, nullptr));
  if (pair->leaf == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-cert: '", files.cert, "' holds no PEM certificate (", OpensslError(), ")"));
  }
  pair->chain.reset(sk_X509_new_null());
  while (X509* next = PEM_read_bio_X509(certs.get(), nullptr, &NoPassphrase, nullptr)) {
    sk_X509_push(pair->chain.get(), next);
  }
  ERR_clear_error();  // the end of the file
  BioPtr key(BIO_new_file(files.key.c_str(), "r"), &BIO_free);
  if (key != nullptr) pair->key.reset(PEM_read_bio_PrivateKey(key.get(), nullptr, &NoPassphrase, nullptr));
  if (pair->key == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key: '", files.key, "' holds no unencrypted PEM private key (", OpensslError(), ")"));
  }
  if (X509_check_private_key(pair->leaf.get(), pair->key.get()) != 1) {
    ERR_clear_error();
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key: '", files.key, "' is not the private key of --tls-cert '", files.cert, "'"));
  }
  return pair;
}

absl::StatusOr<std::shared_ptr<const HttpsCredentials::ClientCa>> HttpsCredentials::ReadClientCa(
    const std::string& file) {
  auto ca = std::make_shared<ClientCa>();
  ca->store.reset(X509_STORE_new());
  ca->names.reset(sk_X509_NAME_new_null());
  BioPtr pem(BIO_new_file(file.c_str(), "r"), &BIO_free);
  int anchors = 0;
  while (pem != nullptr && ca->store != nullptr && ca->names != nullptr) {
    X509Ptr cert(PEM_read_bio_X509(pem.get(), nullptr, &NoPassphrase, nullptr), &X509_free);
    if (cert == nullptr) break;
    X509_NAME* subject = X509_NAME_dup(X509_get_subject_name(cert.get()));
    if (X509_STORE_add_cert(ca->store.get(), cert.get()) != 1 || subject == nullptr ||
        sk_X509_NAME_push(ca->names.get(), subject) == 0) {
      X509_NAME_free(subject);
      return absl::InvalidArgumentError(
          absl::StrCat("--tls-client-ca: '", file, "' cannot be used (", OpensslError(), ")"));
    }
    ++anchors;
  }
  if (anchors == 0) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-client-ca: '", file, "' holds no PEM certificate (", OpensslError(), ")"));
  }
  ERR_clear_error();  // the end of the file
  return ca;
}

}  // namespace sgplan::server
