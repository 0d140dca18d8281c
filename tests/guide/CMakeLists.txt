sgplan_add_test(guide_table_yaml_test unit SOURCES guide_table_yaml_test.cc LIBS sgplan::guide)
