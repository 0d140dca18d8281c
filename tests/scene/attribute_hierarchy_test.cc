// Attribute hierarchy: valid YAML holding every floor, room (with connections) and object with its id, and
// its size report.
#include "core/scene/attribute_hierarchy.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <set>
#include <string>
#include <vector>

#include "core/scene/generator.h"
#include "core/scene/scene_graph_builder.h"

namespace sgplan::scene {
namespace {

TEST(AttributeHierarchy, ListsEveryEntityWithItsIdAndParsesAsYaml) {
  absl::StatusOr<SceneGraph> g = DemoScene();
  ASSERT_TRUE(g.ok());
  const AttributeHierarchy h = BuildAttributeHierarchy(*g);
  EXPECT_EQ(h.bytes, h.yaml.size());
  EXPECT_EQ(h.approx_tokens, (h.bytes + 3) / 4);
  const YAML::Node root = YAML::Load(h.yaml);
  ASSERT_EQ(root["floors"].size(), g->floors().size());
  std::set<uint64_t> rooms, objects;
  for (const YAML::Node& floor : root["floors"]) {
    const Entity* f = g->FindFloor(floor["id"].as<uint64_t>());
    ASSERT_NE(f, nullptr);
    for (const YAML::Node& room : floor["rooms"]) {
      const uint64_t id = room["id"].as<uint64_t>();
      rooms.insert(id);
      const EntityIndex r = *g->FindEntity(EntityKind::kRoom, id);
      EXPECT_EQ(room["name"].as<std::string>(), g->entity(r).name);
      EXPECT_EQ(room["conn"].size(), g->connected(r).size());
      if (room["objs"]) {
        for (const YAML::Node& o : room["objs"]) {
          objects.insert(o["id"].as<uint64_t>());
          EXPECT_EQ(g->entity(g->FindObject(o["id"].as<uint64_t>())->parent).id, id);
        }
      }
    }
  }
  EXPECT_EQ(rooms.size(), g->rooms().size());
  EXPECT_EQ(objects.size(), g->objects().size());
}

TEST(AttributeHierarchy, QuotesNamesYamlWouldMisread) {
  SceneGraphBuilder b;
  EntitySpec floor;
  floor.entity.kind = EntityKind::kFloor;
  floor.entity.id = 1;
  floor.entity.name = "ground: main";
  const EntityIndex f = b.AddEntity(floor);
  EntitySpec room;
  room.entity.kind = EntityKind::kRoom;
  room.entity.id = 2;
  room.entity.name = "kid's room, [blue]";
  room.parent_id = 1;
  b.AddEntity(room);
  b.AddNode({0, 0, 0}, f, kNoEntity);
  absl::StatusOr<SceneGraph> g = std::move(b).Build();
  ASSERT_TRUE(g.ok());
  const YAML::Node root = YAML::Load(BuildAttributeHierarchy(*g).yaml);
  EXPECT_EQ(root["floors"][0]["name"].as<std::string>(), "ground: main");
  EXPECT_EQ(root["floors"][0]["rooms"][0]["name"].as<std::string>(), "kid's room, [blue]");
}

// Names that a YAML loader would read as a boolean, null or number, or that hold line breaks, tabs or control
// characters, come back as the same strings, quoted (yaml-cpp tags a quoted scalar "!", a plain one "?").
TEST(AttributeHierarchy, NamesThatLookLikeOtherValuesOrHoldControlCharactersStayStrings) {
  const std::vector<std::string> names = {"null", "True", "no",      "1e3",      "0x1F", "~",    ".inf",
                                          "- x",  "a\nb", "tab\tin", "bell\x07", "x: y", "#tag", " padded"};
  SceneGraphBuilder b;
  EntitySpec floor;
  floor.entity.kind = EntityKind::kFloor;
  floor.entity.id = 1;
  floor.entity.name = "floor";
  const EntityIndex f = b.AddEntity(floor);
  for (size_t i = 0; i < names.size(); ++i) {
    EntitySpec room;
    room.entity.kind = EntityKind::kRoom;
    room.entity.id = 10 + i;
    room.entity.name = names[i];
    room.parent_id = 1;
    b.AddEntity(room);
  }
  b.AddNode({0, 0, 0}, f, kNoEntity);
  absl::StatusOr<SceneGraph> g = std::move(b).Build();
  ASSERT_TRUE(g.ok()) << g.status();
  const std::string yaml = BuildAttributeHierarchy(*g).yaml;
  const YAML::Node rooms = YAML::Load(yaml)["floors"][0]["rooms"];
  ASSERT_EQ(rooms.size(), names.size()) << yaml;
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(rooms[i]["name"].as<std::string>(), names[i]) << yaml;
    EXPECT_EQ(rooms[i]["name"].Tag(), "!") << "'" << names[i] << "' is not quoted:\n" << yaml;
  }
  // Ordinary names stay plain: the hierarchy is compact for the prompt's token count.
  EXPECT_NE(yaml.find("name: floor"), std::string::npos) << yaml;
}

}  // namespace
}  // namespace sgplan::scene
