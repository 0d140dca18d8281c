#include "cli/rpc_client.h"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <google/protobuf/util/json_util.h>

#include "absl/strings/ascii.h"
#include "absl/strings/numbers.h"
#include "absl/strings/str_cat.h"
#include "absl/strings/str_split.h"

namespace sgplan::cli {

namespace {

// Adds the bearer token to every call's initial metadata. An interceptor rather than call credentials:
// gRPC refuses call credentials on plaintext channels, and loopback plaintext servers may require tokens.
class BearerTokenInterceptor final : public grpc::experimental::Interceptor {
 public:
  explicit BearerTokenInterceptor(const std::string* token) : token_(token) {}
  void Intercept(grpc::experimental::InterceptorBatchMethods* methods) override {
    if (methods->QueryInterceptionHookPoint(grpc::experimental::InterceptionHookPoints::PRE_SEND_INITIAL_METADATA)) {
      methods->GetSendInitialMetadata()->insert({"authorization", "Bearer " + *token_});
    }
    methods->Proceed();
  }

 private:
  const std::string* token_;
};

class BearerTokenFactory final : public grpc::experimental::ClientInterceptorFactoryInterface {
 public:
  explicit BearerTokenFactory(std::string token) : token_(std::move(token)) {}
  grpc::experimental::Interceptor* CreateClientInterceptor(grpc::experimental::ClientRpcInfo*) override {
    return new BearerTokenInterceptor(&token_);
  }

 private:
  const std::string token_;
};

absl::StatusOr<std::string> ReadFile(const std::string& path, const std::string& option) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return absl::InvalidArgumentError(absl::StrCat("--", option, ": cannot read '", path, "'"));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

absl::Status LoadSecurityFiles(const std::string& tls_ca_file, const std::string& tls_cert_file,
                               const std::string& tls_key_file, const std::string& token_file, GlobalOptions* options) {
  if (tls_cert_file.empty() != tls_key_file.empty()) {
    return absl::InvalidArgumentError("--tls-cert and --tls-key: give both or neither");
  }
  const std::pair<const std::string*, std::pair<std::string*, const char*>> files[] = {
      {&tls_ca_file, {&options->tls_ca_pem, "tls-ca"}},
      {&tls_cert_file, {&options->tls_cert_pem, "tls-cert"}},
      {&tls_key_file, {&options->tls_key_pem, "tls-key"}}};
  for (const auto& [path, target] : files) {
    if (path->empty()) continue;
    absl::StatusOr<std::string> text = ReadFile(*path, target.second);
    if (!text.ok()) return text.status();
    *target.first = *std::move(text);
    options->tls = true;
  }
  if (!token_file.empty()) {
    absl::StatusOr<std::string> text = ReadFile(token_file, "token-file");
    if (!text.ok()) return text.status();
    // The first token line; blank and # lines are skipped like in the server's token file.
    options->token.clear();
    for (absl::string_view line : absl::StrSplit(*text, '\n')) {
      line = absl::StripAsciiWhitespace(line);
      if (line.empty() || line.front() == '#') continue;
      options->token = std::string(line);
      break;
    }
    if (options->token.empty()) {
      return absl::InvalidArgumentError(absl::StrCat("--token-file: '", token_file, "' holds no token"));
    }
  }
  return absl::OkStatus();
}

std::shared_ptr<grpc::Channel> ServerChannel(const GlobalOptions& options) {
  grpc::ChannelArguments arguments;
  arguments.SetMaxReceiveMessageSize(256 << 20);
  arguments.SetMaxSendMessageSize(256 << 20);
  std::shared_ptr<grpc::ChannelCredentials> credentials = grpc::InsecureChannelCredentials();
  if (options.tls) {
    grpc::SslCredentialsOptions ssl;
    ssl.pem_root_certs = options.tls_ca_pem;  // "" = the system's roots
    ssl.pem_cert_chain = options.tls_cert_pem;
    ssl.pem_private_key = options.tls_key_pem;
    credentials = grpc::SslCredentials(ssl);
    if (!options.tls_server_name.empty()) arguments.SetSslTargetNameOverride(options.tls_server_name);
  }
  std::vector<std::unique_ptr<grpc::experimental::ClientInterceptorFactoryInterface>> interceptors;
  if (!options.token.empty()) interceptors.push_back(std::make_unique<BearerTokenFactory>(options.token));
  return grpc::experimental::CreateCustomChannelWithInterceptors(options.server, credentials, arguments,
                                                                 std::move(interceptors));
}

std::unique_ptr<sgplan::v1::ScenePlanner::Stub> PlannerStub(const GlobalOptions& options) {
  return sgplan::v1::ScenePlanner::NewStub(ServerChannel(options));
}

int ReportRpcError(const std::string& command, const grpc::Status& status) {
  static const char* kNames[] = {
      "OK",        "CANCELLED",      "UNKNOWN",           "INVALID_ARGUMENT",   "DEADLINE_EXCEEDED",
      "NOT_FOUND", "ALREADY_EXISTS", "PERMISSION_DENIED", "RESOURCE_EXHAUSTED", "FAILED_PRECONDITION",
      "ABORTED",   "OUT_OF_RANGE",   "UNIMPLEMENTED",     "INTERNAL",           "UNAVAILABLE",
      "DATA_LOSS", "UNAUTHENTICATED"};
  const int code = static_cast<int>(status.error_code());
  std::fprintf(stderr, "sgplan %s: %s: %s\n", command.c_str(), code >= 0 && code <= 16 ? kNames[code] : "?",
               status.error_message().c_str());
  return status.error_code() == grpc::StatusCode::UNAVAILABLE ? kExitUnavailable : kExitFailure;
}

int ReportUsage(const std::string& command, const std::string& message) {
  std::fprintf(stderr, "sgplan %s: %s (see 'sgplan help')\n", command.c_str(), message.c_str());
  return kExitUsage;
}

absl::StatusOr<std::vector<uint64_t>> ParseUintList(const std::string& text, const std::string& what) {
  std::vector<uint64_t> values;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    uint64_t value = 0;
    if (!absl::SimpleAtoi(part, &value)) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": '", part, "' is not a whole number"));
    }
    values.push_back(value);
  }
  return values;
}

absl::StatusOr<std::vector<double>> ParseDoubleList(const std::string& text, const std::string& what) {
  std::vector<double> values;
  for (absl::string_view part : absl::StrSplit(text, ',', absl::SkipWhitespace())) {
    double value = 0;
    if (!absl::SimpleAtod(part, &value)) {
      return absl::InvalidArgumentError(absl::StrCat(what, ": '", part, "' is not a number"));
    }
    values.push_back(value);
  }
  return values;
}

std::string ToJsonLine(const google::protobuf::Message& message) {
  std::string json;
  google::protobuf::util::JsonPrintOptions options;
  options.preserve_proto_field_names = false;
  (void)google::protobuf::util::MessageToJsonString(message, &json, options);
  return json;
}

}  // namespace sgplan::cli
