// Aliases, ap_dict.txt parsing and scene-id checks with "closest existing ids" hints.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/ltl/atom_binding.h"
#include "core/ltl/syntax.h"

namespace sgplan::ltl {
namespace {

using ::testing::HasSubstr;

TEST(LtlAtomBinding, ApDictRenamesSpotAtomsToPropositions) {
  auto aliases = ParseApDict("{'reach(object_21)': 'p1', \"enter(room_10)\": 'p2'}\n", "ap_dict.txt");
  ASSERT_TRUE(aliases.ok()) << aliases.status();
  EXPECT_EQ(aliases->at("p1"), "reach(object_21)");
  FormulaStore store;
  auto f = ParseSpotPrefix("F & p1 p2", store);
  auto renamed = RenameAtoms(store, *f, *aliases, true);
  ASSERT_TRUE(renamed.ok());
  EXPECT_EQ(ToInfix(store, *renamed), "F(reach(object_21) & enter(room_10))");
  auto missing = RenameAtoms(store, *ParseSpotPrefix("& p1 p9", store), *aliases, true);
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.status().message(), HasSubstr("'p9'"));
  EXPECT_TRUE(RenameAtoms(store, *ParseSpotPrefix("& p1 p9", store), *aliases, false).ok());
}

TEST(LtlAtomBinding, ApDictErrors) {
  EXPECT_FALSE(ParseApDict("['a']", "d").ok());
  EXPECT_FALSE(ParseApDict("{'a': 'p1', 'b': 'p1'}", "d").ok());
  EXPECT_THAT(ParseApDict("{'a' 'p1'}", "d.txt").status().message(), HasSubstr("d.txt: character"));
}

TEST(LtlAtomBinding, SceneAtomsAreChecked) {
  const SceneIds scene{{1, 2, 4, 10, 13, 30}, {43, 44}, {0, 1}, {45}};
  FormulaStore store;
  EXPECT_TRUE(CheckAtomsAgainstScene(
                  store, *ParseInfix("F (enter(room_13) & reach(object_43)) & G !enter(floor_1)", store), scene)
                  .ok());
  auto unknown = CheckAtomsAgainstScene(store, *ParseInfix("F enter(room_12)", store), scene);
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(unknown.message(), HasSubstr("no room with id 12"));
  EXPECT_THAT(unknown.message(), HasSubstr("room_10, room_13"));
  auto removed = CheckAtomsAgainstScene(store, *ParseInfix("F reach(object_45)", store), scene);
  EXPECT_EQ(removed.code(), absl::StatusCode::kNotFound);
  EXPECT_THAT(removed.message(), HasSubstr("no object with id 45 (a scene update removed it)"));
  auto shape = CheckAtomsAgainstScene(store, *ParseInfix("F go(room_1)", store), scene);
  ASSERT_FALSE(shape.ok());
  EXPECT_THAT(shape.message(), HasSubstr("expected enter(room_<id>)"));
  auto no_floors = CheckAtomsAgainstScene(store, *ParseInfix("F enter(floor_3)", store), SceneIds{});
  EXPECT_THAT(no_floors.message(), HasSubstr("no floors at all"));
}

TEST(LtlAtomBinding, ParseSceneAtomKinds) {
  EXPECT_EQ(ParseSceneAtom("reach(object_7)")->kind, AtomKind::kReachObject);
  EXPECT_EQ(ParseSceneAtom("enter(floor_2)")->id, 2);
  EXPECT_FALSE(ParseSceneAtom("enter(room_)").ok());
  EXPECT_FALSE(ParseSceneAtom("enter(room_x)").ok());
}

}  // namespace
}  // namespace sgplan::ltl
