#include "server/replica_generations.h"

namespace sgplan::server {
namespace {

std::string Lookup(const absl::flat_hash_map<std::string, std::string>& map, const std::string& key) {
  auto it = map.find(key);
  return it == map.end() ? "" : it->second;
}

}  // namespace

std::string ReplicaGenerations::Scene(const std::string& scene_id) const {
  absl::MutexLock lock(&mutex_);
  auto it = scenes_.find(scene_id);
  return it == scenes_.end() ? "" : it->second.generation;
}

std::string ReplicaGenerations::Mission(const std::string& scene_id, const std::string& mission_id) const {
  absl::MutexLock lock(&mutex_);
  auto it = scenes_.find(scene_id);
  return it == scenes_.end() ? "" : Lookup(it->second.missions, mission_id);
}

std::string ReplicaGenerations::Guide(const std::string& scene_id, const std::string& mission_id) const {
  absl::MutexLock lock(&mutex_);
  auto it = scenes_.find(scene_id);
  return it == scenes_.end() ? "" : Lookup(it->second.guides, mission_id);
}

void ReplicaGenerations::SetScene(const std::string& scene_id, const std::string& generation) {
  absl::MutexLock lock(&mutex_);
  SceneCopies& copies = scenes_[scene_id];
  if (copies.generation != generation) copies = SceneCopies{generation, {}, {}};
}

void ReplicaGenerations::SetMission(const std::string& scene_id, const std::string& mission_id,
                                    const std::string& generation) {
  absl::MutexLock lock(&mutex_);
  SceneCopies& copies = scenes_[scene_id];
  copies.missions[mission_id] = generation;
  copies.guides.erase(mission_id);
}

void ReplicaGenerations::SetGuide(const std::string& scene_id, const std::string& mission_id,
                                  const std::string& generation) {
  absl::MutexLock lock(&mutex_);
  scenes_[scene_id].guides[mission_id] = generation;
}

void ReplicaGenerations::ForgetScene(const std::string& scene_id) {
  absl::MutexLock lock(&mutex_);
  scenes_.erase(scene_id);
}

}  // namespace sgplan::server
