#include "server/scene_registry.h"

#include <limits>
#include <optional>
#include <utility>

#include "absl/strings/str_cat.h"
#include "absl/synchronization/notification.h"
#include "absl/time/clock.h"
#include "core/common/sha256.h"
#include "core/common/status_macros.h"
#include "core/common/text_excerpt.h"
#include "core/common/wait_polling.h"
#include "server/not_found.h"

namespace sgplan::server {

// A load in progress: later requests for the same source wait on `done` and share the result.
struct SceneRegistry::InFlight {
  absl::Notification done;
  absl::StatusOr<std::shared_ptr<const SceneEntry>> result = absl::UnknownError("load did not finish");
};

namespace {

// The scene's content fed to a SHA-256: arrays as their bytes, texts after their length (so that no two
// sequences of texts feed the same bytes).
class SceneHasher {
 public:
  template <typename T>
  void Add(std::span<const T> values) {
    sha_.Update(values);
  }
  void Add(absl::string_view text) {
    const uint64_t size = text.size();
    sha_.Update(std::span<const uint64_t>(&size, 1));
    sha_.Update(text);
  }
  std::string HexDigest() { return common::ToHex(sha_.Finish()); }

 private:
  common::Sha256 sha_;
};

}  // namespace

std::string SceneDigest(const scene::SceneGraph& graph) {
  SceneHasher sha;
  std::vector<double> xyz;
  xyz.reserve(graph.num_nodes() * 3);
  std::vector<int32_t> places;
  places.reserve(graph.num_nodes() * 2);
  for (scene::NodeIndex n = 0; n < graph.num_nodes(); ++n) {
    const Eigen::Vector3d& p = graph.position(n);
    xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
    places.insert(places.end(), {graph.node_floor(n), graph.node_room(n)});
  }
  sha.Add(std::span<const double>(xyz));
  sha.Add(std::span<const int32_t>(places));
  sha.Add(graph.edge_offsets());
  sha.Add(graph.edge_targets());
  sha.Add(graph.edge_costs());
  for (scene::EntityIndex e = 0; e < static_cast<scene::EntityIndex>(graph.num_entities()); ++e) {
    const scene::Entity& entity = graph.entity(e);
    sha.Add(absl::StrCat(entity.id, "/", static_cast<int>(entity.kind), "/", entity.kind_name, "/", entity.name, "/",
                         entity.parent));
    sha.Add(graph.members(e));
  }
  return sha.HexDigest();
}

namespace {

// Edited objects by id, then the added ones' order (which fixes their entity indices).
void AddObjectEdits(const scene::SceneEdits& edits, SceneHasher& sha) {
  sha.Add(absl::string_view("objects"));
  for (const auto& [id, edit] : edits.ObjectEdits()) {
    const scene::Entity& e = edit.entity;
    sha.Add(absl::StrCat(id, "/", edit.loaded_index, "/", edit.present, "/", e.parent, "/", e.affordances.size()));
    sha.Add(absl::string_view(e.name));
    for (const std::string& affordance : e.affordances) sha.Add(absl::string_view(affordance));
    const double place[6] = {e.centre.x(), e.centre.y(), e.centre.z(), e.size.x(), e.size.y(), e.size.z()};
    sha.Add(std::span<const double>(place));
  }
  sha.Add(edits.AddedObjects());
}

}  // namespace

std::string SceneVersionDigest(const std::string& loaded_digest, const scene::SceneEdits& edits) {
  const std::vector<scene::NodeIndex> blocked = edits.BlockedNodes();
  const std::vector<std::pair<scene::EntityIndex, scene::EntityIndex>> closed = edits.ClosedPassages();
  const std::vector<std::pair<scene::NodeIndex, double>> factors = edits.CostFactors();
  if (blocked.empty() && closed.empty() && factors.empty() && !edits.HasObjectEdits()) return loaded_digest;
  SceneHasher sha;
  sha.Add(absl::string_view("scene version of"));
  sha.Add(absl::string_view(loaded_digest));
  sha.Add(absl::string_view("blocked"));
  sha.Add(std::span<const scene::NodeIndex>(blocked));
  sha.Add(absl::string_view("closed"));
  for (const auto& [a, b] : closed) {
    const scene::EntityIndex rooms[2] = {a, b};
    sha.Add(std::span<const scene::EntityIndex>(rooms));
  }
  sha.Add(absl::string_view("factors"));
  for (const auto& [node, factor] : factors) {
    sha.Add(std::span<const scene::NodeIndex>(&node, 1));
    sha.Add(std::span<const double>(&factor, 1));
  }
  if (edits.HasObjectEdits()) AddObjectEdits(edits, sha);
  return sha.HexDigest();
}

absl::StatusOr<std::shared_ptr<const SceneEntry>> SceneRegistry::Load(const std::string& scene_id,
                                                                      const std::string& source_key,
                                                                      const Loader& loader,
                                                                      const common::Interrupt* stop) {
  std::shared_ptr<InFlight> flight;
  bool leader = false;
  {
    absl::MutexLock lock(&mutex_);
    if (std::optional<absl::StatusOr<std::shared_ptr<const SceneEntry>>> found = FindLoaded(scene_id, source_key)) {
      return *std::move(found);
    }
    if (!source_key.empty()) flight = JoinOrStartFlight(source_key, &leader);
  }
  if (flight != nullptr && !leader) {
    SGPLAN_RETURN_IF_ERROR(AwaitFlight(*flight, stop));
    if (!flight->result.ok() || scene_id.empty() || (*flight->result)->scene_id == scene_id) return flight->result;
    return Load(scene_id, source_key, loader, stop);  // bind our id to the now-loaded source
  }

  const absl::Time start = absl::Now();
  absl::StatusOr<scene::SceneGraph> graph = loader();
  absl::StatusOr<std::shared_ptr<const SceneEntry>> result;
  if (!graph.ok()) {
    result = graph.status();
  } else {
    result = InsertLoaded(NewEntry(scene_id, source_key, *std::move(graph), start));
  }
  if (leader) FinishFlight(source_key, *flight, result);
  return result;
}

// The scene Load answers with before loading anything: the one bound to `scene_id` (ALREADY_EXISTS when from
// another source), or one loaded from `source_key` under another id (shared, the new id bound to it); none else.
std::optional<absl::StatusOr<std::shared_ptr<const SceneEntry>>> SceneRegistry::FindLoaded(
    const std::string& scene_id, const std::string& source_key) {
  if (!scene_id.empty()) {
    auto it = scenes_.find(scene_id);
    if (it != scenes_.end()) {
      if (!source_key.empty() && it->second->source_key == source_key) {
        Touch(scene_id);
        return std::shared_ptr<const SceneEntry>(it->second);
      }
      return absl::AlreadyExistsError(absl::StrCat("scene_id '", scene_id, "' is already loaded from ",
                                                   it->second->source_key, "; DeleteScene it first"));
    }
  }
  if (source_key.empty()) return std::nullopt;
  // Same source already loaded under another id: share the graph, bind the new id (not an updated version's).
  for (auto& [id, entry] : scenes_) {
    if (entry->source_key != source_key || entry->version > 0) continue;
    if (scene_id.empty() || scene_id == id) {
      Touch(id);
      return std::shared_ptr<const SceneEntry>(entry);
    }
    auto alias = std::make_shared<SceneEntry>(*entry);
    alias->scene_id = scene_id;
    alias->missions = std::make_shared<MissionStore>(planners_, scene_id);
    return Insert(std::move(alias));
  }
  return std::nullopt;
}

// The load of `source_key` in progress, or a new one that this call leads (`*leader` set).
std::shared_ptr<SceneRegistry::InFlight> SceneRegistry::JoinOrStartFlight(const std::string& source_key, bool* leader) {
  auto it = loading_.find(source_key);
  if (it != loading_.end()) return it->second;
  auto flight = std::make_shared<InFlight>();
  loading_[source_key] = flight;
  *leader = true;
  return flight;
}

// The entry for a graph just loaded; an empty id or key is derived from the graph's digest.
std::shared_ptr<SceneEntry> SceneRegistry::NewEntry(const std::string& scene_id, const std::string& source_key,
                                                    scene::SceneGraph&& graph, absl::Time start) const {
  auto entry = std::make_shared<SceneEntry>();
  entry->digest = SceneDigest(graph);
  entry->source_key = source_key.empty() ? absl::StrCat("inline:", entry->digest) : source_key;
  entry->hierarchy = scene::BuildAttributeHierarchy(graph);
  entry->memory_bytes = graph.MemoryBytes();
  entry->graph = std::make_shared<const scene::SceneGraph>(std::move(graph));
  entry->loaded = entry->graph;
  entry->loaded_digest = entry->digest;
  entry->load_seconds = absl::ToDoubleSeconds(absl::Now() - start);
  entry->scene_id = scene_id.empty() ? absl::StrCat("scene-", entry->digest.substr(0, 12)) : scene_id;
  entry->missions = std::make_shared<MissionStore>(planners_, entry->scene_id);
  return entry;
}

// Binds a loaded entry under its id; a scene already bound there is kept when it has the same content.
absl::StatusOr<std::shared_ptr<const SceneEntry>> SceneRegistry::InsertLoaded(std::shared_ptr<SceneEntry> entry) {
  absl::MutexLock lock(&mutex_);
  auto existing = scenes_.find(entry->scene_id);
  if (existing != scenes_.end()) {
    return existing->second->digest == entry->digest
               ? absl::StatusOr<std::shared_ptr<const SceneEntry>>(existing->second)
               : absl::AlreadyExistsError(
                     absl::StrCat("scene_id '", entry->scene_id, "' is already loaded with other content"));
  }
  return Insert(std::move(entry));
}

// Ends the leader's load of `source_key`: the calls waiting on `flight` wake up to its result.
void SceneRegistry::FinishFlight(const std::string& source_key, InFlight& flight,
                                 const absl::StatusOr<std::shared_ptr<const SceneEntry>>& result) {
  absl::MutexLock lock(&mutex_);
  loading_.erase(source_key);
  flight.result = result;
  flight.done.Notify();
}

absl::Status SceneRegistry::AwaitFlight(InFlight& flight, const common::Interrupt* stop) {
  if (stop == nullptr || !stop->enabled()) {
    flight.done.WaitForNotification();
    return absl::OkStatus();
  }
  // The interrupt is polled, not waited on: a client's cancel reaches it as a flag.
  return common::WaitPolling(
      stop, [&flight](absl::Duration period) { return flight.done.WaitForNotificationWithTimeout(period); },
      "waiting for another call's load of the same source", "scene load");
}

std::shared_ptr<const SceneEntry> SceneRegistry::Insert(std::shared_ptr<SceneEntry> entry) {
  const std::string id = entry->scene_id;
  evicted_.erase(id);
  scenes_[id] = entry;
  Touch(id);
  EvictOverBudget(id);
  return entry;
}

void SceneRegistry::Touch(const std::string& scene_id) { last_use_[scene_id] = ++clock_; }

void SceneRegistry::EvictOverBudget(const std::string& keep) {
  // Aliases share one graph; count each graph once.
  auto total = [this]() ABSL_EXCLUSIVE_LOCKS_REQUIRED(mutex_) {
    absl::flat_hash_map<const scene::SceneGraph*, size_t> graphs;
    for (const auto& [id, entry] : scenes_) graphs[entry->graph.get()] = entry->memory_bytes;
    size_t sum = 0;
    for (const auto& [graph, bytes] : graphs) sum += bytes;
    return sum;
  };
  while (scenes_.size() > 1 && total() > memory_budget_bytes_) {
    std::string oldest;
    uint64_t oldest_use = std::numeric_limits<uint64_t>::max();
    for (const auto& [id, use] : last_use_) {
      if (id != keep && use < oldest_use) {
        oldest = id;
        oldest_use = use;
      }
    }
    if (oldest.empty()) break;
    evicted_[oldest] = absl::StrCat("evicted to stay within the scene memory budget of ", memory_budget_bytes_,
                                    " bytes; LoadScene it again");
    scenes_.erase(oldest);
    last_use_.erase(oldest);
  }
}

absl::StatusOr<std::shared_ptr<const SceneEntry>> SceneRegistry::Get(const std::string& scene_id) {
  absl::MutexLock lock(&mutex_);
  auto it = scenes_.find(scene_id);
  if (it == scenes_.end()) {
    auto why = evicted_.find(scene_id);
    return SceneNotLoaded(scene_id, why == evicted_.end() ? "" : why->second);
  }
  Touch(scene_id);
  return std::shared_ptr<const SceneEntry>(it->second);
}

std::vector<std::shared_ptr<const SceneEntry>> SceneRegistry::List() const {
  absl::MutexLock lock(&mutex_);
  std::vector<std::shared_ptr<const SceneEntry>> out;
  for (const auto& [id, entry] : scenes_) out.push_back(entry);
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a->scene_id < b->scene_id; });
  return out;
}

bool SceneRegistry::Delete(const std::string& scene_id) {
  absl::MutexLock lock(&mutex_);
  last_use_.erase(scene_id);
  evicted_.erase(scene_id);
  return scenes_.erase(scene_id) > 0;
}

absl::Status SceneRegistry::Replace(const SceneEntry& current, std::shared_ptr<SceneEntry> next) {
  std::shared_ptr<const SceneEntry> replaced;  // freed after the lock
  absl::MutexLock lock(&mutex_);
  auto it = scenes_.find(current.scene_id);
  if (it == scenes_.end()) {
    auto why = evicted_.find(current.scene_id);
    return SceneNotLoaded(current.scene_id, why == evicted_.end() ? "" : why->second);
  }
  if (it->second.get() != &current) {
    return absl::AbortedError(absl::StrCat("scene '", current.scene_id, "' was updated by another call (now version ",
                                           it->second->version, "); retry"));
  }
  replaced = std::exchange(it->second, std::move(next));
  Touch(current.scene_id);
  EvictOverBudget(current.scene_id);
  return absl::OkStatus();
}

size_t SceneRegistry::memory_bytes() const {
  absl::MutexLock lock(&mutex_);
  size_t sum = 0;
  for (const auto& [id, entry] : scenes_) sum += entry->memory_bytes;
  return sum;
}

}  // namespace sgplan::server
