#include "server/auth_credentials.h"

#include <cstdio>
#include <cstdlib>

#include <grpc/grpc.h>
#include <grpc/slice.h>

#include "absl/strings/str_cat.h"
#include "absl/strings/string_view.h"

namespace sgplan::server {
namespace {

absl::string_view View(const grpc_slice& slice) {
  return absl::string_view(reinterpret_cast<const char*>(GRPC_SLICE_START_PTR(slice)), GRPC_SLICE_LENGTH(slice));
}

// Runs on the call's path before any handler; the check is cheap and never blocks, so it answers inline.
void ProcessMetadata(void* state, grpc_auth_context* /*context*/, const grpc_metadata* md, size_t num_md,
                     grpc_process_auth_metadata_done_cb done, void* user_data) {
  const std::shared_ptr<const TokenAuthenticator> authenticator =
      (*static_cast<std::shared_ptr<const TokenAuthenticatorSource>*>(state))->Get();
  absl::string_view method;
  absl::string_view authorization;
  const grpc_metadata* authorization_md = nullptr;
  int authorization_count = 0;
  for (size_t i = 0; i < num_md; ++i) {
    const absl::string_view key = View(md[i].key);
    if (key == ":path") {
      method = View(md[i].value);
    } else if (key == "authorization") {
      authorization = View(md[i].value);
      authorization_md = &md[i];
      ++authorization_count;
    }
  }
  // Which of several headers a proxy, the check and the per-client limit would each read is not defined: refused.
  const absl::Status status =
      authorization_count > 1 && !authenticator->IsPublic(method)
          ? absl::UnauthenticatedError(
                absl::StrCat(method, ": ", authorization_count, " 'authorization' metadata entries; send exactly one"))
          : authenticator->Check(method, authorization);
  if (!status.ok()) {
    const std::string message(status.message());
    done(user_data, nullptr, 0, nullptr, 0, GRPC_STATUS_UNAUTHENTICATED, message.c_str());
    return;
  }
  // The header stays on the call: the per-client plan limit keys on its digest (ClientIdOfAuthorization), and
  // no handler reads or logs it otherwise. (The auth context cannot carry the id instead: it belongs to the
  // connection, which calls with different tokens may share.)
  (void)authorization_md;
  done(user_data, nullptr, 0, nullptr, 0, GRPC_STATUS_OK, nullptr);
}

void DestroyState(void* state) { delete static_cast<std::shared_ptr<const TokenAuthenticatorSource>*>(state); }

}  // namespace

AuthenticatingServerCredentials::AuthenticatingServerCredentials(
    grpc_server_credentials* core_credentials, std::shared_ptr<const TokenAuthenticatorSource> authenticator)
    : core_credentials_(core_credentials) {
  if (authenticator == nullptr) return;
  grpc_auth_metadata_processor processor{};
  processor.process = ProcessMetadata;
  processor.destroy = DestroyState;
  processor.state = new std::shared_ptr<const TokenAuthenticatorSource>(std::move(authenticator));
  grpc_server_credentials_set_auth_metadata_processor(core_credentials_, processor);
}

AuthenticatingServerCredentials::~AuthenticatingServerCredentials() {
  grpc_server_credentials_release(core_credentials_);
}

void AuthenticatingServerCredentials::SetAuthMetadataProcessor(
    const std::shared_ptr<grpc::AuthMetadataProcessor>& /*processor*/) {
  // Replacing the token check silently would open the server; this is a programming error.
  std::fputs("AuthenticatingServerCredentials: SetAuthMetadataProcessor is not supported\n", stderr);
  std::abort();
}

int AuthenticatingServerCredentials::AddPortToServer(const std::string& addr, grpc_server* server) {
  return grpc_server_add_http2_port(server, addr.c_str(), core_credentials_);
}

}  // namespace sgplan::server
