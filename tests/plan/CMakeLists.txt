sgplan_add_test(plan_search_engine_test unit SOURCES amra_star_synthetic_test.cc ltl_product_fields_test.cc
  LIBS sgplan::plan)
sgplan_add_test(plan_paper_scenes_test unit SOURCES paper_scenes_test.cc LIBS sgplan::plan sgplan_paper_mission_support)
sgplan_add_test(plan_precompute_interrupt_test unit SOURCES precompute_interrupt_test.cc LIBS sgplan::plan)
sgplan_add_test(plan_start_position_test unit SOURCES start_position_test.cc LIBS sgplan::plan)
sgplan_add_test(plan_infeasible_reason_test unit SOURCES infeasible_reason_test.cc LIBS sgplan::plan GTest::gmock)
sgplan_add_test(plan_hard_missions_test unit SOURCES hard_missions_test.cc LIBS sgplan::plan sgplan_paper_mission_support)
sgplan_add_test(plan_mission_progress_test unit SOURCES mission_progress_test.cc LIBS sgplan::plan)
sgplan_add_test(plan_scene_update_test unit SOURCES scene_update_plans_test.cc LIBS sgplan::plan)
