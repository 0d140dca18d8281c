// The unary RPCs as JSON over HTTP (POST /v1/<Method>): the body is the request in the proto's JSON mapping
// (protobuf's own parser: an unknown field or a malformed body is 400 naming what is wrong), the call goes through
// a gRPC channel to the service itself (in-process), so that its checks, limits, logs and counters are the gRPC
// port's own, and the answer comes back in the JSON mapping, or as the status's HTTP code with a JSON body
// {"code": <gRPC code number>, "status": "<gRPC code name>", "message": "..."}. A client that hangs up cancels its
// call, as on the gRPC port.
#ifndef SGPLAN_SERVER_HTTP_JSON_API_H_
#define SGPLAN_SERVER_HTTP_JSON_API_H_

#include <functional>
#include <memory>
#include <string>

#include <grpcpp/grpcpp.h>

#include "absl/container/flat_hash_map.h"
#include "absl/status/status.h"
#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "absl/time/time.h"
#include "server/waypoint_json_cache.h"
#include "sgplan/v1/scene_planner.grpc.pb.h"

namespace sgplan::server {

struct HttpReply {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
};

// A message in the JSON mapping, every field printed (zero values included).
std::string MessageJson(const google::protobuf::Message& message);
// The same, appended to *out (no copy of a large message's text).
void AppendMessageJson(const google::protobuf::Message& message, std::string* out);

// The HTTP status for a gRPC status code (google.rpc's mapping: INVALID_ARGUMENT 400, UNAUTHENTICATED 401,
// NOT_FOUND 404, ABORTED 409, RESOURCE_EXHAUSTED 429, UNAVAILABLE 503, DEADLINE_EXCEEDED 504, ...).
int HttpStatusOf(absl::StatusCode code);
// The JSON error body and HTTP status of a status.
HttpReply ErrorReply(const absl::Status& status);

// Who an HTTP request comes from, as its call to the service passes it on.
struct HttpCaller {
  std::string authorization;  // the Authorization header: the call's metadata
  std::string peer;           // forwarded_peer.h: HttpClientPeer of the connection
};

class HttpJsonApi {
 public:
  // `forwarding_secret` goes with each call's forwarded peer (forwarded_peer.h); empty: no peer is forwarded.
  HttpJsonApi(std::shared_ptr<grpc::Channel> service, std::string forwarding_secret);

  bool Has(absl::string_view method) const { return methods_.contains(method); }
  // One call of `method` (Has() it) on behalf of `caller` with `timeout` as its deadline. While it runs,
  // `client_gone` (may be null) is asked every 100 ms whether the HTTP client hung up; once it has, the call is
  // cancelled, as a gRPC client's hang-up cancels it.
  HttpReply Call(absl::string_view method, absl::string_view json_body, const HttpCaller& caller,
                 absl::Duration timeout, const std::function<bool()>& client_gone = nullptr) const;
  // Plan as Server-Sent Events (http_plan_events.h): each PlanUpdate written by `write_event` as an event `update`
  // with its JSON, heartbeat comments between them, and an event `end` holding {"code", "status", "message"} of
  // the call's status. A `write_event` that returns false (the client went away) cancels the plan.
  void PlanEvents(absl::string_view json_body, const HttpCaller& caller, absl::Duration timeout,
                  const std::function<bool(absl::string_view event)>& write_event) const;
  // GetStats through the same channel (for /metrics).
  absl::StatusOr<sgplan::v1::ServerStats> Stats(const HttpCaller& caller, absl::Duration timeout) const;

 private:
  using Method = std::function<HttpReply(sgplan::v1::ScenePlanner::Stub&, grpc::ClientContext&,
                                         absl::string_view json_body, const std::function<bool()>& client_gone)>;
  void PrepareContext(grpc::ClientContext& context, const HttpCaller& caller, absl::Duration timeout) const;

  std::unique_ptr<sgplan::v1::ScenePlanner::Stub> stub_;
  const std::string forwarding_secret_;
  mutable WaypointJsonCache waypoint_json_;  // shared by the event streams (synchronised)
  absl::flat_hash_map<std::string, Method> methods_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_HTTP_JSON_API_H_
