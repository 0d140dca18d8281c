# sgplan::scene — the scene graph model, its native format, the reference-grid importer, the generator,
# labeling and the attribute hierarchy.
add_library(sgplan_scene STATIC
  scene_graph.cc
  scene_graph_objects.cc
  scene_graph_builder.cc
  png_gray_image.cc
  distance_transform.cc
  reference_building.cc
  grid_reach.cc
  grid_scene_assembly.cc
  grid_import.cc
  labeling.cc
  attribute_hierarchy.cc
  native_format.cc
  spark_dsg_format.cc
  spark_dsg_sax.cc
  spark_dsg_labels.cc
  spark_dsg_import.cc
  scene_loader.cc
  scene_edits.cc
  object_placement.cc
  convex_outline.cc
  scene_map.cc
  generator.cc)
find_package(nlohmann_json 3 REQUIRED)
add_library(sgplan::scene ALIAS sgplan_scene)
target_include_directories(sgplan_scene PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_scene
  PUBLIC sgplan::common sgplan::common_io sgplan::proto_messages Eigen3::Eigen absl::status absl::statusor absl::strings absl::str_format
         absl::flat_hash_map absl::span
  PRIVATE PNG::PNG yaml-cpp nlohmann_json::nlohmann_json)
