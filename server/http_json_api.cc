#include "server/http_json_api.h"

#include <google/protobuf/struct.pb.h>
#include <google/protobuf/util/json_util.h>

#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "server/forwarded_peer.h"
#include "server/http_plan_events.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;
namespace pb = ::google::protobuf;

// The stub's callback API (`class`: the stub's async() hides the type's plain name).
using AsyncStub = class v1::ScenePlanner::Stub::async;
// A unary method of it: it returns at once and calls back with the status.
template <typename Request, typename Response>
using AsyncMethod = void (AsyncStub::*)(grpc::ClientContext*, const Request*, Response*,
                                        std::function<void(grpc::Status)>);

constexpr absl::Duration kHeartbeat = absl::Milliseconds(250);
// How often a running unary call looks whether its HTTP client is still there.
constexpr absl::Duration kClientCheck = absl::Milliseconds(100);

}  // namespace

void AppendMessageJson(const pb::Message& message, std::string* out) {
  static const pb::util::JsonPrintOptions options = [] {
    pb::util::JsonPrintOptions o;
    o.always_print_primitive_fields = true;  // a reader sees every field, zero values included
    return o;
  }();
  const size_t before = out->size();
  if (pb::util::MessageToJsonString(message, out, options).ok()) return;
  out->resize(before);
  out->append("{}");
}

std::string MessageJson(const pb::Message& message) {
  std::string out;
  AppendMessageJson(message, &out);
  return out;
}

namespace {

// The request in `body` (empty: all defaults); InvalidArgument naming the message type and what is wrong.
absl::Status ParseRequest(absl::string_view body, pb::Message* request) {
  pb::util::JsonParseOptions options;
  options.ignore_unknown_fields = false;
  const pb::util::Status parsed =
      pb::util::JsonStringToMessage(body.empty() ? "{}" : std::string(body), request, options);
  if (parsed.ok()) return absl::OkStatus();
  return absl::InvalidArgumentError(absl::StrCat("the body is not a ", request->GetDescriptor()->full_name(),
                                                 " in JSON: ", std::string(parsed.message())));
}

// Waits for the end of a call, cancelling it (as a gRPC client's hang-up does) once its HTTP client is gone.
void AwaitCall(absl::Notification& finished, grpc::ClientContext& context, const std::function<bool()>& client_gone) {
  while (!finished.WaitForNotificationWithTimeout(kClientCheck)) {
    if (client_gone == nullptr || !client_gone()) continue;
    context.TryCancel();
    finished.WaitForNotification();
    return;
  }
}

// A typed call: JSON in, the stub's method, JSON out.
template <typename Request, typename Response>
std::function<HttpReply(v1::ScenePlanner::Stub&, grpc::ClientContext&, absl::string_view, const std::function<bool()>&)>
Unary(AsyncMethod<Request, Response> method) {
  return [method](v1::ScenePlanner::Stub& stub, grpc::ClientContext& context, absl::string_view body,
                  const std::function<bool()>& client_gone) {
    Request request;
    if (absl::Status parsed = ParseRequest(body, &request); !parsed.ok()) return ErrorReply(parsed);
    Response response;
    grpc::Status status;
    absl::Notification finished;
    (stub.async()->*method)(&context, &request, &response, [&status, &finished](grpc::Status end) {
      status = std::move(end);
      finished.Notify();
    });
    AwaitCall(finished, context, client_gone);
    if (!status.ok()) {
      return ErrorReply(absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message()));
    }
    return HttpReply{200, MessageJson(response)};
  };
}

}  // namespace

int HttpStatusOf(absl::StatusCode code) {
  switch (code) {
    case absl::StatusCode::kOk:
      return 200;
    case absl::StatusCode::kInvalidArgument:
    case absl::StatusCode::kFailedPrecondition:
    case absl::StatusCode::kOutOfRange:
      return 400;
    case absl::StatusCode::kUnauthenticated:
      return 401;
    case absl::StatusCode::kPermissionDenied:
      return 403;
    case absl::StatusCode::kNotFound:
      return 404;
    case absl::StatusCode::kAborted:
    case absl::StatusCode::kAlreadyExists:
      return 409;
    case absl::StatusCode::kResourceExhausted:
      return 429;
    case absl::StatusCode::kCancelled:
      return 499;
    case absl::StatusCode::kUnimplemented:
      return 501;
    case absl::StatusCode::kUnavailable:
      return 503;
    case absl::StatusCode::kDeadlineExceeded:
      return 504;
    default:
      return 500;
  }
}

HttpReply ErrorReply(const absl::Status& status) {
  pb::Struct body;
  (*body.mutable_fields())["code"].set_number_value(static_cast<double>(status.code()));
  (*body.mutable_fields())["status"].set_string_value(absl::StatusCodeToString(status.code()));
  (*body.mutable_fields())["message"].set_string_value(std::string(status.message()));
  return HttpReply{HttpStatusOf(status.code()), MessageJson(body)};
}

HttpJsonApi::HttpJsonApi(std::shared_ptr<grpc::Channel> service, std::string forwarding_secret)
    : stub_(v1::ScenePlanner::NewStub(service)), forwarding_secret_(std::move(forwarding_secret)) {
  using Stub = AsyncStub;
  const std::pair<std::string, Method> methods[] = {
      {"LoadScene", Unary(&Stub::LoadScene)},
      {"ListScenes", Unary(&Stub::ListScenes)},
      {"GetScene", Unary(&Stub::GetScene)},
      {"DeleteScene", Unary(&Stub::DeleteScene)},
      {"TranslateMission", Unary(&Stub::TranslateMission)},
      {"CompileMission", Unary(&Stub::CompileMission)},
      {"GenerateGuidance", Unary(&Stub::GenerateGuidance)},
      {"ValidatePath", Unary(&Stub::ValidatePath)},
      {"RenderPlan", Unary(&Stub::RenderPlan)},
      {"GetStats", Unary(&Stub::GetStats)},
      {"UpdateScene", Unary(&Stub::UpdateScene)},
      {"GetSceneMap", Unary(&Stub::GetSceneMap)},
  };
  for (const auto& [name, method] : methods) methods_.emplace(name, method);
}

void HttpJsonApi::PrepareContext(grpc::ClientContext& context, const HttpCaller& caller, absl::Duration timeout) const {
  context.set_deadline(absl::ToChronoTime(absl::Now() + timeout));
  if (!caller.authorization.empty()) context.AddMetadata("authorization", caller.authorization);
  ForwardPeer(context, caller.peer, forwarding_secret_);
}

absl::StatusOr<v1::ServerStats> HttpJsonApi::Stats(const HttpCaller& caller, absl::Duration timeout) const {
  grpc::ClientContext context;
  PrepareContext(context, caller, timeout);
  v1::ServerStats stats;
  const grpc::Status status = stub_->GetStats(&context, v1::GetStatsRequest(), &stats);
  if (!status.ok()) return absl::Status(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
  return stats;
}

void HttpJsonApi::PlanEvents(absl::string_view json_body, const HttpCaller& caller, absl::Duration timeout,
                             const std::function<bool(absl::string_view event)>& write_event) const {
  v1::PlanRequest request;
  if (absl::Status parsed = ParseRequest(json_body, &request); !parsed.ok()) {
    write_event(ServerSentEvent("end", ErrorReply(parsed).body));
    return;
  }
  grpc::ClientContext context;
  PrepareContext(context, caller, timeout);
  StreamPlanEvents(*stub_, context, request, kHeartbeat, write_event, waypoint_json_);
}

HttpReply HttpJsonApi::Call(absl::string_view method, absl::string_view json_body, const HttpCaller& caller,
                            absl::Duration timeout, const std::function<bool()>& client_gone) const {
  auto it = methods_.find(method);
  if (it == methods_.end()) {
    return ErrorReply(absl::NotFoundError(absl::StrCat("no unary method '", method, "'")));
  }
  grpc::ClientContext context;
  PrepareContext(context, caller, timeout);
  return it->second(*stub_, context, json_body, client_gone);
}

}  // namespace sgplan::server
