#include "server/http_plan_events.h"

#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "absl/synchronization/notification.h"
#include "server/http_json_api.h"
#include "server/plan_update_json.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// "event: update\ndata: JSON\n\n", the JSON printed in place (a path's JSON is tens of kilobytes).
std::string UpdateEvent(v1::PlanUpdate& update, PlanUpdateJson& printer) {
  std::string event = "event: update\ndata: ";
  printer.Append(update, &event);
  event.append("\n\n");
  return event;
}

// The stream's writes, from the reading thread (events) and the waiting one (heartbeats), one at a time. The first
// that fails (the client is gone) cancels the call; later ones are dropped.
class EventWriter {
 public:
  EventWriter(grpc::ClientContext& context, const std::function<bool(absl::string_view)>& write)
      : context_(context), write_(write) {}

  void Write(absl::string_view event) ABSL_LOCKS_EXCLUDED(mutex_) {
    absl::MutexLock lock(&mutex_);
    last_write_ = absl::Now();
    if (client_gone_ || write_(event)) return;
    client_gone_ = true;
    context_.TryCancel();  // the plan stops and gives its slot back, as on a gRPC client's cancel
  }
  // A heartbeat comment unless something was written within `interval`.
  void KeepAlive(absl::Duration interval) ABSL_LOCKS_EXCLUDED(mutex_) {
    {
      absl::MutexLock lock(&mutex_);
      if (absl::Now() - last_write_ < interval) return;
    }
    Write(": still planning\n\n");
  }

 private:
  grpc::ClientContext& context_;
  const std::function<bool(absl::string_view)>& write_;
  absl::Mutex mutex_;
  absl::Time last_write_ ABSL_GUARDED_BY(mutex_) = absl::Now();
  bool client_gone_ ABSL_GUARDED_BY(mutex_) = false;
};

// Reads the call and writes each update as it arrives, on this thread: a hand-off to another thread would cost
// each update a wake-up, milliseconds on a busy machine.
void StreamPlan(v1::ScenePlanner::Stub& stub, grpc::ClientContext& context, const v1::PlanRequest& request,
                EventWriter& events, WaypointJsonCache& waypoints) {
  std::unique_ptr<grpc::ClientReader<v1::PlanUpdate>> reader = stub.Plan(&context, request);
  v1::PlanUpdate update;
  PlanUpdateJson printer(waypoints);
  while (reader->Read(&update)) events.Write(UpdateEvent(update, printer));
  const grpc::Status status = reader->Finish();
  const absl::Status end(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
  events.Write(ServerSentEvent("end", ErrorReply(end).body));
}

}  // namespace

std::string ServerSentEvent(absl::string_view name, absl::string_view json) {
  return absl::StrCat("event: ", name, "\ndata: ", json, "\n\n");  // the JSON printer writes no line feed
}

void StreamPlanEvents(v1::ScenePlanner::Stub& stub, grpc::ClientContext& context, const v1::PlanRequest& request,
                      absl::Duration heartbeat, const std::function<bool(absl::string_view)>& write,
                      WaypointJsonCache& waypoints) {
  EventWriter events(context, write);
  absl::Notification ended;
  std::thread reading([&] {
    StreamPlan(stub, context, request, events, waypoints);
    ended.Notify();
  });
  while (!ended.WaitForNotificationWithTimeout(heartbeat)) events.KeepAlive(heartbeat);
  reading.join();
}

}  // namespace sgplan::server
