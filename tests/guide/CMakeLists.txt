sgplan_add_test(guide_table_yaml_test unit SOURCES guide_table_yaml_test.cc LIBS sgplan::guide)
sgplan_add_test(guide_yaml_limits_test unit SOURCES guide_yaml_limits_test.cc LIBS sgplan::guide)
