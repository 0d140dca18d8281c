// The workflow registry on Redis (the deployment's own, shared with the LLM response cache). Keys, all under
// `sgplan:registry:v1:` and none with a TTL — so a Redis whose eviction policy is volatile-lru (README,
// "Deployment") never evicts them while it evicts the cache's entries, which all have one:
//   scenes                 set of scene ids
//   scene:<id>             SceneRecord
//   scene-request:<id>     LoadSceneRequest (inline scenes and file bytes included)
//   scene-version:<id>     "<generation>:<version>" of scene:<id>, what a scene update is conditional on
//   missions:<id>          hash mission id -> MissionRecord
//   guides:<id>            hash mission id -> GuideRecord
//   guide-generations:<id> hash mission id -> the guide's generation
// Writes that change several keys run as one MULTI/EXEC transaction; a scene update as one script, checked
// against scene-version.
#ifndef SGPLAN_SERVER_REDIS_REGISTRY_H_
#define SGPLAN_SERVER_REDIS_REGISTRY_H_

#include <memory>
#include <string>

#include "redis/redis_connection.h"
#include "server/workflow_registry.h"

namespace sgplan::server {

class RedisRegistry final : public WorkflowRegistry {
 public:
  explicit RedisRegistry(std::unique_ptr<redis::Connection> connection) : connection_(std::move(connection)) {}

  absl::Status PutScene(const sgplan::v1::SceneRecord& record, const sgplan::v1::LoadSceneRequest& request) override;
  absl::StatusOr<std::optional<sgplan::v1::LoadSceneRequest>> FindSceneRequest(const std::string& scene_id) override;
  absl::StatusOr<std::vector<sgplan::v1::SceneRecord>> ListScenes() override;
  absl::Status PutSceneUpdate(const sgplan::v1::SceneRecord& record, const sgplan::v1::SceneUpdate& update,
                              uint64_t expected_version) override;
  absl::StatusOr<std::vector<sgplan::v1::SceneUpdate>> FindSceneUpdates(const std::string& scene_id,
                                                                        uint64_t first_version,
                                                                        uint64_t count) override;
  absl::Status DeleteScene(const std::string& scene_id) override;
  absl::Status PutMission(const std::string& scene_id, const sgplan::v1::MissionRecord& record) override;
  absl::Status PutGuide(const std::string& scene_id, const std::string& mission_id,
                        const sgplan::v1::GuideRecord& guide) override;
  absl::StatusOr<std::optional<sgplan::v1::GuideRecord>> FindGuide(const std::string& scene_id,
                                                                   const std::string& mission_id) override;
  absl::StatusOr<Found> Find(const std::string& scene_id, const std::string& mission_id) override;
  std::string Describe() const override { return connection_->Describe(); }

 private:
  const std::unique_ptr<redis::Connection> connection_;
};

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_REDIS_REGISTRY_H_
