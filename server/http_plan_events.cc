#include "server/http_plan_events.h"

#include <deque>
#include <memory>
#include <thread>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/mutex.h"
#include "server/http_json_api.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;

// What the reading thread hands the writing one.
struct EventQueue {
  absl::Mutex mutex;
  std::deque<std::string> events ABSL_GUARDED_BY(mutex);
  bool finished ABSL_GUARDED_BY(mutex) = false;

  void Push(std::string event, bool last) {
    absl::MutexLock lock(&mutex);
    events.push_back(std::move(event));
    finished = last;
  }
  // The events so far (empty after `wait` without one); *finished once the last is among them.
  std::deque<std::string> Take(absl::Duration wait, bool* done) {
    absl::MutexLock lock(&mutex);
    mutex.AwaitWithTimeout(
        absl::Condition(
            +[](EventQueue* q) ABSL_EXCLUSIVE_LOCKS_REQUIRED(q->mutex) { return q->finished || !q->events.empty(); },
            this),
        wait);
    *done = finished;
    return std::exchange(events, {});
  }
};

void ReadPlan(v1::ScenePlanner::Stub& stub, grpc::ClientContext& context, const v1::PlanRequest& request,
              EventQueue& queue) {
  std::unique_ptr<grpc::ClientReader<v1::PlanUpdate>> reader = stub.Plan(&context, request);
  v1::PlanUpdate update;
  while (reader->Read(&update)) queue.Push(ServerSentEvent("update", MessageJson(update)), false);
  const grpc::Status status = reader->Finish();
  const absl::Status end(static_cast<absl::StatusCode>(status.error_code()), status.error_message());
  queue.Push(ServerSentEvent("end", ErrorReply(end).body), true);
}

}  // namespace

std::string ServerSentEvent(absl::string_view name, absl::string_view json) {
  return absl::StrCat("event: ", name, "\ndata: ", json, "\n\n");  // the JSON printer writes no line feed
}

void StreamPlanEvents(v1::ScenePlanner::Stub& stub, grpc::ClientContext& context, const v1::PlanRequest& request,
                      absl::Duration heartbeat, const std::function<bool(absl::string_view)>& write) {
  EventQueue queue;
  std::thread reading([&] { ReadPlan(stub, context, request, queue); });
  bool client_gone = false, done = false;
  while (!done) {
    std::deque<std::string> events = queue.Take(heartbeat, &done);
    if (client_gone) continue;  // drained until the cancelled call ends
    if (events.empty()) events.push_back(": still planning\n\n");
    for (const std::string& event : events) {
      if (write(event)) continue;
      client_gone = true;
      context.TryCancel();  // the plan stops and gives its slot back, as on a gRPC client's cancel
      break;
    }
  }
  reading.join();
}

}  // namespace sgplan::server
