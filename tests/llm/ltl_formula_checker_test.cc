// The service's FormulaChecker over core/ltl: word-prefix candidates parse with token-position errors, atoms
// bind to the scene with the closest-id message, unsatisfiable formulas are refused, co-safety is reported;
// the SceneContext of a generated scene has its ids, rooms' categories and objects' rooms.
#include "llm_client/ltl_formula_checker.h"

#include "absl/strings/match.h"
#include "core/scene/attribute_hierarchy.h"
#include "core/scene/generator.h"
#include "gtest/gtest.h"
#include "llm_client/scene_context_builder.h"
#include "tests/support/paper_llm_inputs.h"

namespace sgplan::llm {
namespace {

LtlFormulaChecker SmallChecker() {
  SceneContext scene;
  scene.room_ids = {3, 4};
  scene.object_ids = {7};
  scene.floor_ids = {0};
  return LtlFormulaChecker::ForScene(scene);
}

TEST(LtlFormulaCheckerTest, AcceptsAWordListAndNormalisesToInfix) {
  absl::StatusOr<CheckedFormula> checked =
      SmallChecker().Check("['EVENTUALLY', 'AND', 'enter(room_3)', 'EVENTUALLY', 'reach(object_7)']");
  ASSERT_TRUE(checked.ok()) << checked.status();
  EXPECT_EQ(checked->formula, "F(enter(room_3) & F reach(object_7))");
  EXPECT_EQ(checked->propositions, (std::vector<std::string>{"enter(room_3)", "reach(object_7)"}));
  EXPECT_TRUE(checked->co_safe);
}

TEST(LtlFormulaCheckerTest, ReportsNonCoSafeFormulas) {
  absl::StatusOr<CheckedFormula> checked =
      SmallChecker().Check("['AND', 'EVENTUALLY', 'enter(room_3)', 'ALWAYS', 'NEGATION', 'enter(room_4)']");
  ASSERT_TRUE(checked.ok()) << checked.status();
  EXPECT_FALSE(checked->co_safe);
}

TEST(LtlFormulaCheckerTest, SyntaxErrorsNameTheToken) {
  absl::StatusOr<CheckedFormula> checked = SmallChecker().Check("['EVENTUALLY', 'AND', 'enter(room_3)']");
  ASSERT_FALSE(checked.ok());
  EXPECT_EQ(checked.status().code(), absl::StatusCode::kInvalidArgument);
  EXPECT_TRUE(absl::StrContains(checked.status().message(), "token")) << checked.status();
}

TEST(LtlFormulaCheckerTest, UnknownIdsListTheClosestOnes) {
  absl::StatusOr<CheckedFormula> checked = SmallChecker().Check("['EVENTUALLY', 'enter(room_5)']");
  ASSERT_FALSE(checked.ok());
  EXPECT_TRUE(absl::StrContains(checked.status().message(), "room_5")) << checked.status();
  EXPECT_TRUE(absl::StrContains(checked.status().message(), "4")) << checked.status();
}

TEST(LtlFormulaCheckerTest, UnsatisfiableFormulasAreRefused) {
  absl::StatusOr<CheckedFormula> checked =
      SmallChecker().Check("['AND', 'EVENTUALLY', 'enter(room_3)', 'ALWAYS', 'NEGATION', 'enter(room_3)']");
  ASSERT_FALSE(checked.ok());
  EXPECT_TRUE(absl::StrContains(checked.status().message(), "unsatisfiable")) << checked.status();
}

TEST(LtlFormulaCheckerTest, PaperGptFormulasAreAcceptedOverTheirScenes) {
  if (testing::PaperScenesDir().empty()) GTEST_SKIP() << "paper scenes not found under " << SGPLAN_SHARED_DIR;
  for (const char* scene_name : {"Allensville", "Benevolence"}) {
    std::optional<SceneContext> scene = testing::LoadPaperSceneContext(scene_name);
    ASSERT_TRUE(scene.has_value());
    const LtlFormulaChecker checker = LtlFormulaChecker::ForScene(*scene);
    for (int number = 1; number <= 5; ++number) {
      std::optional<testing::PaperMission> mission = testing::LoadPaperMission(scene_name, number);
      ASSERT_TRUE(mission.has_value());
      absl::StatusOr<CheckedFormula> checked = checker.Check(mission->gpt_formula);
      EXPECT_TRUE(checked.ok()) << mission->dir << ": " << checked.status();
    }
  }
}

TEST(SceneContextFromGraphTest, DemoSceneIdsCategoriesAndObjectRooms) {
  absl::StatusOr<scene::SceneGraph> demo = scene::DemoScene();
  ASSERT_TRUE(demo.ok()) << demo.status();
  const scene::AttributeHierarchy hierarchy = scene::BuildAttributeHierarchy(*demo);
  const SceneContext context = SceneContextFromGraph(*demo, hierarchy);
  EXPECT_EQ(context.hierarchy_yaml, hierarchy.yaml);
  EXPECT_EQ(context.room_ids.size(), demo->rooms().size());
  EXPECT_EQ(context.object_ids.size(), demo->objects().size());
  EXPECT_EQ(context.floor_ids.size(), demo->floors().size());
  EXPECT_EQ(context.room_names.at(20), "kitchen");
  ASSERT_TRUE(context.object_room.contains(32));
  EXPECT_TRUE(context.room_ids.contains(context.object_room.at(32)));
}

}  // namespace
}  // namespace sgplan::llm
