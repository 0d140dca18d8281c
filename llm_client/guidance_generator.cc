#include "llm_client/guidance_generator.h"

#include <algorithm>
#include <atomic>
#include <optional>
#include <thread>

#include "absl/strings/str_cat.h"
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

}  // namespace

GuidanceGenerator::GuidanceGenerator(ChatClient* client, const PromptLibrary* prompts, int concurrency)
    : client_(client), prompts_(prompts), concurrency_(std::max(1, concurrency)) {}

absl::StatusOr<GuidanceResult> GuidanceGenerator::Generate(const GuidanceJob& job,
                                                           const CancellationToken* cancel) const {
  if (job.scene == nullptr) return absl::InvalidArgumentError("guidance job has no scene");
  absl::StatusOr<const PromptTemplate*> prompt = prompts_->Get("guidance");
  if (!prompt.ok()) return prompt.status();
  for (int64_t room : job.rooms) {
    if (!job.scene->room_ids.contains(room)) {
      return absl::InvalidArgumentError(absl::StrCat("guidance job: room_", room, " is not in the scene"));
    }
  }

  // Refused before anything is sent: each prompt costs the endpoint's tokens.
  const uint64_t prompts = uint64_t{job.rooms.size()} * job.states.size();
  const int64_t limit = client_->config().max_guidance_prompts;
  if (prompts > static_cast<uint64_t>(limit)) {
    return absl::ResourceExhaustedError(absl::StrCat("guidance generation needs ", prompts, " prompts (",
                                                     job.rooms.size(), " rooms x ", job.states.size(),
                                                     " automaton states to guide from), over the limit of ", limit,
                                                     " per call (--llm-max-guidance-prompts); no prompt was sent"));
  }

  std::vector<Task> tasks;
  tasks.reserve(prompts);
  for (int64_t room : job.rooms) {
    for (const GuidanceState& state : job.states) {
      absl::StatusOr<std::vector<ChatMessage>> messages =
          RenderPrompt(**prompt, {{"hierarchy", job.scene->hierarchy_yaml},
                                  {"mission", job.mission},
                                  {"current_room", RoomLabel(*job.scene, room)},
                                  {"remaining_mission", state.remaining_mission}});
      if (!messages.ok()) return messages.status();
      tasks.push_back(Task{room, &state, *std::move(messages)});
    }
  }

  const std::string version = (*prompt)->VersionTag();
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
      tasks[i].response = client_->Complete(std::move(request), cancel);
    }
  };
  const size_t threads = std::min<size_t>(concurrency_, tasks.size());
  std::vector<std::thread> pool;
  for (size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
  if (threads > 0) worker();
  for (std::thread& t : pool) t.join();

  if (cancel != nullptr && cancel->IsCancelled()) return absl::CancelledError("guidance generation cancelled");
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
      ParsedGuidance parsed = ParseGuidanceAnswer(task.response->content, *job.scene);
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

}  // namespace sgplan::llm
