add_library(sgplan_scene_test_util STATIC scene_test_util.cc)
target_include_directories(sgplan_scene_test_util PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_scene_test_util PUBLIC PNG::PNG)

sgplan_add_test(scene_graph_builder_test unit SOURCES scene_graph_builder_test.cc LIBS sgplan::scene)
sgplan_add_test(scene_labeling_test unit SOURCES labeling_test.cc LIBS sgplan::scene)
sgplan_add_test(scene_native_format_test unit SOURCES native_format_test.cc LIBS sgplan::scene sgplan_scene_test_util)
sgplan_add_test(scene_generator_test unit SOURCES generator_test.cc LIBS sgplan::scene)
sgplan_add_test(scene_attribute_hierarchy_test unit SOURCES attribute_hierarchy_test.cc LIBS sgplan::scene yaml-cpp)
sgplan_add_test(scene_grid_import_synthetic_test unit SOURCES grid_import_synthetic_test.cc
  LIBS sgplan::scene sgplan_scene_test_util absl::strings)
sgplan_add_test(scene_paper_scene_import_test unit SOURCES paper_scene_import_test.cc
  LIBS sgplan::scene sgplan_scene_test_util yaml-cpp absl::strings)
sgplan_add_test(scene_hostile_grid_import_test unit SOURCES hostile_grid_import_test.cc
  LIBS sgplan::scene sgplan_scene_test_util absl::strings)
sgplan_add_test(scene_spark_dsg_import_test unit SOURCES spark_dsg_import_test.cc LIBS sgplan::scene absl::strings)
sgplan_add_test(scene_edits_test unit SOURCES scene_edits_test.cc LIBS sgplan::scene)
sgplan_add_test(scene_object_edits_test unit SOURCES object_edits_test.cc LIBS sgplan::scene absl::strings)
sgplan_add_test(scene_map_test unit SOURCES scene_map_test.cc LIBS sgplan::scene)
