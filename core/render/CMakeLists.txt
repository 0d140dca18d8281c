# sgplan::render — floor-by-floor pictures of a scene with a plan drawn over it (SVG, PNG; PNG labels by FreeType).
find_package(Freetype REQUIRED)
add_library(sgplan_render STATIC
  floor_canvas.cc
  label_layout.cc
  plan_render.cc
  raster_image.cc
  text_raster.cc)
add_library(sgplan::render ALIAS sgplan_render)
target_include_directories(sgplan_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(sgplan_render PUBLIC sgplan::scene absl::statusor absl::strings absl::str_format
                      PRIVATE PNG::PNG Freetype::Freetype)
