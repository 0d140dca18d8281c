#include "server/redis_registry.h"

#include <utility>

#include "absl/strings/match.h"
#include "absl/strings/str_cat.h"
#include "core/common/status_macros.h"
#include "server/random_ids.h"

namespace sgplan::server {
namespace {

namespace v1 = ::sgplan::v1;
using Command = std::vector<std::string>;

constexpr absl::string_view kPrefix = "sgplan:registry:v1:";

std::string Key(absl::string_view kind, absl::string_view id = "") {
  return id.empty() ? absl::StrCat(kPrefix, kind) : absl::StrCat(kPrefix, kind, ":", id);
}

std::string VersionToken(const v1::SceneRecord& record, uint64_t version) {
  return absl::StrCat(record.generation(), ":", version);
}

// KEYS: scene, scene-version, scene-updates. ARGV: expected token, new token, new record, the token a record written
// without a version key stands for, the update. Returns 1 when written, else the token found.
constexpr absl::string_view kConditionalSceneUpdate = R"lua(
local found = redis.call('GET', KEYS[2]) or ARGV[4]
if found ~= ARGV[1] then return found end
redis.call('SET', KEYS[1], ARGV[3])
redis.call('SET', KEYS[2], ARGV[2])
redis.call('RPUSH', KEYS[3], ARGV[5])
return 1
)lua";

// A stored record: absent for nil, DATA_LOSS naming the key when it does not parse.
template <typename Message>
absl::StatusOr<std::optional<Message>> Decode(const redis::Value& value, absl::string_view key) {
  if (value.is_nil()) return std::optional<Message>();
  Message message;
  if (value.kind != redis::Value::Kind::kString || !message.ParseFromString(value.str)) {
    return absl::DataLossError(absl::StrCat("registry record ", key, " is corrupt"));
  }
  return std::optional<Message>(std::move(message));
}

}  // namespace

absl::StatusOr<std::unique_ptr<WorkflowRegistry>> OpenWorkflowRegistry(absl::string_view url) {
  if (url.empty() || url == "none") return std::unique_ptr<WorkflowRegistry>();
  if (!absl::StartsWith(url, "redis://")) {
    return absl::InvalidArgumentError("--registry-url must be none or redis://[:password@]host:port[/db]");
  }
  SGPLAN_ASSIGN_OR_RETURN(redis::Endpoint endpoint, redis::ParseRedisUrl(url, "--registry-url"));
  SGPLAN_ASSIGN_OR_RETURN(std::unique_ptr<redis::Connection> connection,
                          redis::Connection::Open(std::move(endpoint), "registry"));
  return std::unique_ptr<WorkflowRegistry>(std::make_unique<RedisRegistry>(std::move(connection)));
}

std::string NewRecordGeneration() { return RandomHex128(); }

absl::Status RedisRegistry::PutScene(const v1::SceneRecord& record, const v1::LoadSceneRequest& request) {
  const std::string& id = record.scene_id();
  absl::StatusOr<std::vector<redis::Value>> done = connection_->RunAll({
      {"MULTI"},
      {"SET", Key("scene-request", id), request.SerializeAsString()},
      {"SET", Key("scene", id), record.SerializeAsString()},
      {"SET", Key("scene-version", id), VersionToken(record, record.info().version())},
      {"DEL", Key("scene-updates", id)},  // a scene loaded again starts at version 0
      {"SADD", Key("scenes"), id},
      {"EXEC"},
  });
  return done.status();
}

absl::StatusOr<std::optional<v1::LoadSceneRequest>> RedisRegistry::FindSceneRequest(const std::string& scene_id) {
  const std::string key = Key("scene-request", scene_id);
  SGPLAN_ASSIGN_OR_RETURN(const redis::Value value, connection_->Run({"GET", key}));
  return Decode<v1::LoadSceneRequest>(value, key);
}

absl::StatusOr<std::vector<v1::SceneRecord>> RedisRegistry::ListScenes() {
  SGPLAN_ASSIGN_OR_RETURN(const redis::Value ids, connection_->Run({"SMEMBERS", Key("scenes")}));
  std::vector<Command> gets;
  for (const redis::Value& id : ids.elements) gets.push_back({"GET", Key("scene", id.str)});
  std::vector<v1::SceneRecord> records;
  if (gets.empty()) return records;
  SGPLAN_ASSIGN_OR_RETURN(const std::vector<redis::Value> values, connection_->RunAll(gets));
  for (size_t i = 0; i < values.size(); ++i) {
    SGPLAN_ASSIGN_OR_RETURN(std::optional<v1::SceneRecord> record, Decode<v1::SceneRecord>(values[i], gets[i][1]));
    if (record.has_value()) records.push_back(*std::move(record));  // deleted between the two reads: skipped
  }
  return records;
}

absl::Status RedisRegistry::PutSceneUpdate(const v1::SceneRecord& record, const v1::SceneUpdate& update,
                                           uint64_t expected_version) {
  const std::string& id = record.scene_id();
  SGPLAN_ASSIGN_OR_RETURN(
      const redis::Value written,
      connection_->Run({"EVAL", std::string(kConditionalSceneUpdate), "3", Key("scene", id), Key("scene-version", id),
                        Key("scene-updates", id), VersionToken(record, expected_version),
                        VersionToken(record, record.info().version()), record.SerializeAsString(),
                        VersionToken(record, 0), update.SerializeAsString()}));
  if (written.kind == redis::Value::Kind::kInteger) return absl::OkStatus();
  return absl::AbortedError(absl::StrCat("scene '", id, "' was updated by another replica or loaded again (the ",
                                         "registry holds ", written.str, ", not version ", expected_version,
                                         "); retry"));
}

absl::StatusOr<std::vector<v1::SceneUpdate>> RedisRegistry::FindSceneUpdates(const std::string& scene_id,
                                                                             uint64_t first_version, uint64_t count) {
  std::vector<v1::SceneUpdate> updates;
  if (count == 0) return updates;
  const std::string key = Key("scene-updates", scene_id);
  SGPLAN_ASSIGN_OR_RETURN(const redis::Value values, connection_->Run({"LRANGE", key, absl::StrCat(first_version),
                                                                       absl::StrCat(first_version + count - 1)}));
  for (const redis::Value& value : values.elements) {
    SGPLAN_ASSIGN_OR_RETURN(std::optional<v1::SceneUpdate> update, Decode<v1::SceneUpdate>(value, key));
    if (update.has_value()) updates.push_back(*std::move(update));
  }
  size_t consecutive = 0;  // a list of another load of the scene breaks the run of versions
  while (consecutive < updates.size() && updates[consecutive].version() == first_version + consecutive + 1) {
    ++consecutive;
  }
  if (consecutive != count) {
    return absl::AbortedError(absl::StrCat("the registry lists ", consecutive, " of the ", count, " updates of scene '",
                                           scene_id, "' after version ", first_version,
                                           ": it was loaded again or deleted meanwhile; retry"));
  }
  return updates;
}

absl::Status RedisRegistry::DeleteScene(const std::string& scene_id) {
  return connection_
      ->RunAll({
          {"MULTI"},
          {"DEL", Key("scene", scene_id), Key("scene-request", scene_id), Key("scene-version", scene_id),
           Key("scene-updates", scene_id), Key("missions", scene_id), Key("guides", scene_id),
           Key("guide-generations", scene_id)},
          {"SREM", Key("scenes"), scene_id},
          {"EXEC"},
      })
      .status();
}

absl::Status RedisRegistry::PutMission(const std::string& scene_id, const v1::MissionRecord& record) {
  const std::string& id = record.mission_id();
  return connection_
      ->RunAll({
          {"MULTI"},
          {"HSET", Key("missions", scene_id), id, record.SerializeAsString()},
          {"HDEL", Key("guides", scene_id), id},
          {"HDEL", Key("guide-generations", scene_id), id},
          {"EXEC"},
      })
      .status();
}

absl::Status RedisRegistry::PutGuide(const std::string& scene_id, const std::string& mission_id,
                                     const v1::GuideRecord& guide) {
  return connection_
      ->RunAll({
          {"MULTI"},
          {"HSET", Key("guides", scene_id), mission_id, guide.SerializeAsString()},
          {"HSET", Key("guide-generations", scene_id), mission_id, guide.generation()},
          {"EXEC"},
      })
      .status();
}

absl::StatusOr<std::optional<v1::GuideRecord>> RedisRegistry::FindGuide(const std::string& scene_id,
                                                                        const std::string& mission_id) {
  const std::string key = Key("guides", scene_id);
  SGPLAN_ASSIGN_OR_RETURN(const redis::Value value, connection_->Run({"HGET", key, mission_id}));
  return Decode<v1::GuideRecord>(value, absl::StrCat(key, " ", mission_id));
}

absl::StatusOr<WorkflowRegistry::Found> RedisRegistry::Find(const std::string& scene_id,
                                                            const std::string& mission_id) {
  std::vector<Command> reads = {{"GET", Key("scene", scene_id)}};
  if (!mission_id.empty()) {
    reads.push_back({"HGET", Key("missions", scene_id), mission_id});
    reads.push_back({"HGET", Key("guide-generations", scene_id), mission_id});
  }
  SGPLAN_ASSIGN_OR_RETURN(const std::vector<redis::Value> values, connection_->RunAll(reads));
  Found found;
  SGPLAN_ASSIGN_OR_RETURN(found.scene, Decode<v1::SceneRecord>(values[0], reads[0][1]));
  if (mission_id.empty()) return found;
  SGPLAN_ASSIGN_OR_RETURN(found.mission,
                          Decode<v1::MissionRecord>(values[1], absl::StrCat(reads[1][1], " ", mission_id)));
  if (values[2].kind == redis::Value::Kind::kString) found.guide_generation = values[2].str;
  return found;
}

}  // namespace sgplan::server
