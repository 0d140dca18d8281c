// The shared workflow registry: what clients created — scenes (their LoadScene request and answer), compiled
// missions and their LLM guides — recorded where every replica of the service reads it, so that any replica
// answers any call of a workflow: one that lacks an entry rebuilds it from its record (registry_rpcs.cc). Records
// are sgplan.v1 messages (proto/sgplan/v1/registry.proto). One process without a registry keeps everything in its
// own memory, as before; the registry holds no tokens and no LLM answers (those are the response cache's).
#ifndef SGPLAN_SERVER_WORKFLOW_REGISTRY_H_
#define SGPLAN_SERVER_WORKFLOW_REGISTRY_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "absl/status/statusor.h"
#include "absl/strings/string_view.h"
#include "sgplan/v1/registry.pb.h"
#include "sgplan/v1/scene_planner.pb.h"

namespace sgplan::server {

class WorkflowRegistry {
 public:
  // What one lookup found of a scene and one of its missions (each absent when not recorded).
  struct Found {
    std::optional<sgplan::v1::SceneRecord> scene;
    std::optional<sgplan::v1::MissionRecord> mission;
    std::string guide_generation;  // of the mission's guide; "" = none
  };

  virtual ~WorkflowRegistry() = default;

  // Records a loaded scene with the request that loads it again (scene_id set to the id it got).
  virtual absl::Status PutScene(const sgplan::v1::SceneRecord& record, const sgplan::v1::LoadSceneRequest& request) = 0;
  virtual absl::StatusOr<std::optional<sgplan::v1::LoadSceneRequest>> FindSceneRequest(const std::string& scene_id) = 0;
  virtual absl::StatusOr<std::vector<sgplan::v1::SceneRecord>> ListScenes() = 0;
  // Replaces the scene's record by `record` (the same generation, the next version; its info lists no updates) and
  // appends `update` to the scene's update list, only if the stored record is still at `expected_version` of that
  // generation: ABORTED when another replica's update (or a new load under the id) came first. The updates live
  // apart from the record because every call that names the scene reads the record, and a robot may send thousands.
  virtual absl::Status PutSceneUpdate(const sgplan::v1::SceneRecord& record, const sgplan::v1::SceneUpdate& update,
                                      uint64_t expected_version) = 0;
  // The recorded updates that made versions `first_version` + 1 ... `first_version` + `count`, oldest first.
  // ABORTED when the list does not hold them (the scene was loaded again or deleted since its record was read);
  // DATA_LOSS for an entry that does not parse.
  virtual absl::StatusOr<std::vector<sgplan::v1::SceneUpdate>> FindSceneUpdates(const std::string& scene_id,
                                                                                uint64_t first_version,
                                                                                uint64_t count) = 0;
  // Removes the scene with its missions and guides.
  virtual absl::Status DeleteScene(const std::string& scene_id) = 0;
  // Records a compiled mission; a mission recorded again under its id loses its guide.
  virtual absl::Status PutMission(const std::string& scene_id, const sgplan::v1::MissionRecord& record) = 0;
  virtual absl::Status PutGuide(const std::string& scene_id, const std::string& mission_id,
                                const sgplan::v1::GuideRecord& guide) = 0;
  virtual absl::StatusOr<std::optional<sgplan::v1::GuideRecord>> FindGuide(const std::string& scene_id,
                                                                           const std::string& mission_id) = 0;
  // The scene's record, and the mission's with its guide's generation when `mission_id` is not empty: one round
  // trip, made by every call that names a scene.
  virtual absl::StatusOr<Found> Find(const std::string& scene_id, const std::string& mission_id) = 0;
  // For logs and errors, without credentials.
  virtual std::string Describe() const = 0;
};

// A registry from --registry-url: "" or "none" gives nullptr (no registry); "redis://[:password@]host:port[/db]".
// INVALID_ARGUMENT for any other URL; UNAVAILABLE when the server cannot be reached.
absl::StatusOr<std::unique_ptr<WorkflowRegistry>> OpenWorkflowRegistry(absl::string_view url);

// A new record generation: 128 random bits in hex, telling one load or compile under an id from the next.
std::string NewRecordGeneration();

}  // namespace sgplan::server

#endif  // SGPLAN_SERVER_WORKFLOW_REGISTRY_H_
