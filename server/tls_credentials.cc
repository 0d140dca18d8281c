#include "server/tls_credentials.h"

#include <arpa/inet.h>

#include <fstream>
#include <sstream>

#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/x509.h>

#include "absl/strings/ascii.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "server/auth_credentials.h"

namespace sgplan::server {
namespace {

// Small PEM/token files only: anything beyond 1 MiB is a wrong path, not a certificate.
absl::StatusOr<std::string> ReadSmallFile(const std::string& path, absl::string_view flag) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat(flag, ": cannot read '", path, "'"));
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > (1u << 20)) {
    return absl::InvalidArgumentError(absl::StrCat(flag, ": '", path, "' is larger than 1 MiB"));
  }
  return text.str();
}

using BioPtr = std::unique_ptr<BIO, decltype(&BIO_free)>;

BioPtr MemoryBio(const std::string& pem) {
  return BioPtr(BIO_new_mem_buf(pem.data(), static_cast<int>(pem.size())), &BIO_free);
}

// The certificate and key must parse and belong together; the CA file must hold at least one certificate.
absl::Status CheckPem(const std::string& cert_pem, const std::string& key_pem, const ServerConfig& config) {
  BioPtr cert_bio = MemoryBio(cert_pem);
  std::unique_ptr<X509, decltype(&X509_free)> cert(PEM_read_bio_X509(cert_bio.get(), nullptr, nullptr, nullptr),
                                                   &X509_free);
  if (cert == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-cert: '", config.tls_cert_file, "' holds no PEM certificate"));
  }
  BioPtr key_bio = MemoryBio(key_pem);
  std::unique_ptr<EVP_PKEY, decltype(&EVP_PKEY_free)> key(
      PEM_read_bio_PrivateKey(key_bio.get(), nullptr, nullptr, nullptr), &EVP_PKEY_free);
  if (key == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-key: '", config.tls_key_file, "' holds no unencrypted PEM private key"));
  }
  if (X509_check_private_key(cert.get(), key.get()) != 1) {
    ERR_clear_error();
    return absl::InvalidArgumentError(absl::StrCat(
        "--tls-key: '", config.tls_key_file, "' is not the private key of --tls-cert '", config.tls_cert_file, "'"));
  }
  ERR_clear_error();
  return absl::OkStatus();
}

absl::Status CheckCaPem(const std::string& ca_pem, const ServerConfig& config) {
  BioPtr bio = MemoryBio(ca_pem);
  std::unique_ptr<X509, decltype(&X509_free)> cert(PEM_read_bio_X509(bio.get(), nullptr, nullptr, nullptr), &X509_free);
  ERR_clear_error();
  if (cert == nullptr) {
    return absl::InvalidArgumentError(
        absl::StrCat("--tls-client-ca: '", config.tls_client_ca_file, "' holds no PEM certificate"));
  }
  return absl::OkStatus();
}

}  // namespace

bool IsLoopbackAddress(absl::string_view listen_address) {
  const size_t colon = listen_address.rfind(':');
  absl::string_view host = colon == absl::string_view::npos ? listen_address : listen_address.substr(0, colon);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (absl::AsciiStrToLower(host) == "localhost") return true;
  const std::string text(host);
  in_addr v4{};
  if (inet_pton(AF_INET, text.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, text.c_str(), &v6) == 1) return IN6_IS_ADDR_LOOPBACK(&v6);
  return false;
}

absl::Status CheckTransportPolicy(const ServerConfig& config) {
  if (config.tls_cert_file.empty() != config.tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key: give both or neither");
  }
  const bool tls = !config.tls_cert_file.empty();
  if (!tls && !config.tls_client_ca_file.empty()) {
    return absl::InvalidArgumentError("--tls-client-ca needs --tls-cert and --tls-key");
  }
  if (!tls && !config.allow_insecure_remote && !IsLoopbackAddress(config.listen_address)) {
    return absl::FailedPreconditionError(absl::StrCat(
        "refusing plaintext on non-loopback address ", config.listen_address,
        ": give --tls-cert/--tls-key, listen on 127.0.0.1/localhost/[::1], or pass --allow-insecure-remote"));
  }
  return absl::OkStatus();
}

absl::StatusOr<std::shared_ptr<const TokenAuthenticator>> MakeAuthenticator(const ServerConfig& config) {
  std::vector<std::string> tokens;
  if (!config.auth_token_file.empty()) {
    SGPLAN_ASSIGN_OR_RETURN(const std::string text, ReadSmallFile(config.auth_token_file, "--auth-token-file"));
    SGPLAN_ASSIGN_OR_RETURN(
        tokens, ParseTokens(text, absl::StrCat("--auth-token-file '", config.auth_token_file, "'"), /*commas=*/false));
  }
  tokens.insert(tokens.end(), config.auth_tokens.begin(), config.auth_tokens.end());
  if (tokens.empty()) return std::shared_ptr<const TokenAuthenticator>();
  return std::make_shared<const TokenAuthenticator>(
      tokens, TokenAuthenticator::Options{config.auth_public_health, config.auth_public_reflection});
}

absl::StatusOr<std::shared_ptr<grpc::ServerCredentials>> MakeServerCredentials(
    const ServerConfig& config, std::shared_ptr<const TokenAuthenticatorSource> authenticator) {
  SGPLAN_RETURN_IF_ERROR(CheckTransportPolicy(config));
  if (config.tls_cert_file.empty()) {
    return std::make_shared<AuthenticatingServerCredentials>(grpc_insecure_server_credentials_create(),
                                                             std::move(authenticator));
  }
  SGPLAN_ASSIGN_OR_RETURN(const std::string cert, ReadSmallFile(config.tls_cert_file, "--tls-cert"));
  SGPLAN_ASSIGN_OR_RETURN(const std::string key, ReadSmallFile(config.tls_key_file, "--tls-key"));
  SGPLAN_RETURN_IF_ERROR(CheckPem(cert, key, config));
  const bool mutual = !config.tls_client_ca_file.empty();
  if (mutual) {
    SGPLAN_ASSIGN_OR_RETURN(const std::string ca, ReadSmallFile(config.tls_client_ca_file, "--tls-client-ca"));
    SGPLAN_RETURN_IF_ERROR(CheckCaPem(ca, config));
  }
  // The watcher reads the files once now and again every interval; a rotation that leaves a mismatched or
  // unreadable pair is ignored by it (the previous pair stays in use) until the files are consistent again.
  grpc_tls_certificate_provider* provider = grpc_tls_certificate_provider_file_watcher_create(
      config.tls_key_file.c_str(), config.tls_cert_file.c_str(), mutual ? config.tls_client_ca_file.c_str() : nullptr,
      config.tls_reload_interval_s);
  if (provider == nullptr) return absl::InvalidArgumentError("--tls-cert/--tls-key: gRPC rejected the files");
  grpc_tls_credentials_options* options = grpc_tls_credentials_options_create();
  grpc_tls_credentials_options_set_certificate_provider(options, provider);  // takes its own reference
  grpc_tls_certificate_provider_release(provider);
  grpc_tls_credentials_options_watch_identity_key_cert_pairs(options);
  if (mutual) grpc_tls_credentials_options_watch_root_certs(options);
  grpc_tls_credentials_options_set_cert_request_type(
      options,
      mutual ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY : GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE);
  grpc_server_credentials* core = grpc_tls_server_credentials_create(options);  // owns `options`
  if (core == nullptr) return absl::InvalidArgumentError("--tls-cert/--tls-key: gRPC rejected the key pair");
  return std::make_shared<AuthenticatingServerCredentials>(core, std::move(authenticator));
}

}  // namespace sgplan::server
