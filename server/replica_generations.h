// Which registry record (by generation, workflow_registry.h) this replica's own copy of each scene, mission and
// guide was built from: a copy whose generation is not the registry's is stale (the scene was deleted and loaded
// again, the mission compiled again elsewhere, a newer guide set) and is rebuilt. Internally synchronised.
#ifndef SGPLAN_SERVER_REPLICA_GENERATIONS_H_
#define SGPLAN_SERVER_REPLICA_GENERATIONS_H_

#include <string>

#include "absl/container/flat_hash_map.h"
#include "absl/synchronization/mutex.h"

namespace sgplan::server {

class ReplicaGenerations {
 public:
  // "" when this replica holds no copy built from a record.
  std::string Scene(const std::string& scene_id) const;
  std::string Mission(const std::string& scene_id, const std::string& mission_id) const;
  std::string Guide(const std::string& scene_id, const std::string& mission_id) const;

  void SetScene(const std::string& scene_id, const std::string& generation);
  // A new mission copy has no guide yet.
  void SetMission(const std::string& scene_id, const std::string& mission_id, const std::string& generation);
  void SetGuide(const std::string& scene_id, const std::string& mission_id, const std::string& generation);
  // The scene with its missions and guides.
  void ForgetScene(const std::string& scene_id);

 private:
  struct SceneCopies {
    std::string generation;
    absl::flat_hash_map<std::string, std::string> missions;  // mission id -> generation
    absl::flat_hash_map<std::string, std::string> guides;    // mission id -> generation
  };
  mutable absl::Mutex mutex_;
  absl::flat_hash_map<std::string, SceneCopies> scenes_ ABSL_GUARDED_BY(mutex_);
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_REPLICA_GENERATIONS_H_
