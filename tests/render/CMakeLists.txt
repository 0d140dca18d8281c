sgplan_add_test(render_plan_render_test unit SOURCES plan_render_test.cc LIBS sgplan::render sgplan::scene)
sgplan_add_test(render_text_raster_test unit SOURCES text_raster_test.cc LIBS sgplan::render)
