#include "llm_client/guidance_generator.h"

#include <algorithm>
#include <atomic>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "llm_client/guidance_parser.h"

namespace sgplan::llm {
namespace {

struct Task {
  int64_t room = 0;
  const GuidanceState* state = nullptr;
  std::vector<ChatMessage> messages;
  absl::StatusOr<ChatResponse> response = absl::UnknownError("not run");
};

std::string RoomLabel(const SceneContext& scene, int64_t room) {
  auto name = scene.room_names.find(room);
  if (name == scene.room_names.end() || name->second.empty()) return absl::StrCat("room_", room);
  return absl::StrCat("room_", room, " (", name->second, ")");
}

// Every room of the job is one of its scene's.
absl::Status CheckRooms(const GuidanceJob& job) {
  for (int64_t room : job.rooms) {
    if (!job.scene->room_ids.contains(room)) {
      return absl::InvalidArgumentError(absl::StrCat("guidance job: room_", room, " is not in the scene"));
    }
  }
  return absl::OkStatus();
}

// At most `limit` prompts, checked before anything is sent: each prompt costs the endpoint's tokens.
absl::Status CheckPromptCount(const GuidanceJob& job, int64_t limit) {
  const uint64_t prompts = uint64_t{job.rooms.size()} * job.states.size();
  if (prompts > static_cast<uint64_t>(limit)) {
    return absl::ResourceExhaustedError(absl::StrCat("guidance generation needs ", prompts, " prompts (",
                                                     job.rooms.size(), " rooms x ", job.states.size(),
                                                     " automaton states to guide from), over the limit of ", limit,
                                                     " per call (--llm-max-guidance-prompts); no prompt was sent"));
  }
  return absl::OkStatus();
}

// One task per room and state, its prompt rendered.
absl::StatusOr<std::vector<Task>> RenderTasks(const GuidanceJob& job, const PromptTemplate& prompt) {
  std::vector<Task> tasks;
  tasks.reserve(uint64_t{job.rooms.size()} * job.states.size());
  for (int64_t room : job.rooms) {
    for (const GuidanceState& state : job.states) {
      SGPLAN_ASSIGN_OR_RETURN(std::vector<ChatMessage> messages,
                              RenderPrompt(prompt, {{"hierarchy", job.scene->hierarchy_yaml},
                                                    {"mission", job.mission},
                                                    {"current_room", RoomLabel(*job.scene, room)},
                                                    {"remaining_mission", state.remaining_mission}}));
      tasks.push_back(Task{room, &state, std::move(messages)});
    }
  }
  return tasks;
}

// Sends every task's prompt, on up to `concurrency` threads (this one among them); once `cancel` fires the
// tasks not yet sent are answered CANCELLED.
void SendAll(ChatClient& client, int concurrency, const std::string& version, const CancellationToken* cancel,
             std::vector<Task>& tasks) {
  std::atomic<size_t> next{0};
  auto worker = [&] {
    for (size_t i = next++; i < tasks.size(); i = next++) {
      if (cancel != nullptr && cancel->IsCancelled()) {
        tasks[i].response = absl::CancelledError("guidance generation cancelled");
        continue;
      }
      ChatRequest request;
      request.messages = tasks[i].messages;
      request.template_version = version;
      tasks[i].response = client.Complete(std::move(request), cancel);
    }
  };
  const size_t threads = std::min<size_t>(concurrency, tasks.size());
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  if (threads > 0) worker();
  for (std::thread& t : pool) t.join();
}

// The guide table from the tasks' answers (a failed task's guide left unanswered), with the stats; the first
// failure's status when every task failed.
absl::StatusOr<GuidanceResult> CollectGuides(std::vector<Task>& tasks, const SceneContext& scene) {
  GuidanceResult result;
  GuidanceStats& stats = result.stats;
  std::optional<absl::Status> first_failure;
  for (Task& task : tasks) {
    stats.requests++;
    guide::Guide guide;
    if (!task.response.ok()) {
      stats.failed++;
      if (!first_failure) first_failure = task.response.status();
      guide.answered = false;
    } else {
      stats.answered++;
      if (task.response->from_cache) {
        stats.cache_hits++;
      } else {
        stats.usage += task.response->usage;
      }
      ParsedGuidance parsed = ParseGuidanceAnswer(task.response->content, scene);
      stats.calls_kept += static_cast<int>(parsed.calls.size());
      stats.calls_dropped_invalid += parsed.dropped_invalid;
      stats.calls_dropped_unknown += parsed.dropped_unknown;
      guide.calls = std::move(parsed.calls);
    }
    result.table.Set(task.room, task.state->state, std::move(guide));
  }
  if (first_failure) {
    stats.first_error = std::string(first_failure->message());
    if (stats.answered == 0) {
      return absl::Status(first_failure->code(), absl::StrCat("guidance generation: all ", stats.requests,
                                                              " requests failed; first: ", stats.first_error));
    }
  }
  return result;
}

}  // namespace

GuidanceGenerator::GuidanceGenerator(ChatClient* client, const PromptLibrary* prompts, int concurrency)
    : client_(client), prompts_(prompts), concurrency_(std::max(1, concurrency)) {}

absl::StatusOr<GuidanceResult> GuidanceGenerator::Generate(const GuidanceJob& job,
                                                           const CancellationToken* cancel) const {
  if (job.scene == nullptr) return absl::InvalidArgumentError("guidance job has no scene");
  SGPLAN_ASSIGN_OR_RETURN(const PromptTemplate* prompt, prompts_->Get("guidance"));
  SGPLAN_RETURN_IF_ERROR(CheckRooms(job));
  SGPLAN_RETURN_IF_ERROR(CheckPromptCount(job, client_->config().max_guidance_prompts));
  SGPLAN_ASSIGN_OR_RETURN(std::vector<Task> tasks, RenderTasks(job, *prompt));
  SendAll(*client_, concurrency_, prompt->VersionTag(), cancel, tasks);
  if (cancel != nullptr && cancel->IsCancelled()) return absl::CancelledError("guidance generation cancelled");
  return CollectGuides(tasks, *job.scene);
}

}  // namespace sgplan::llm
