sgplan_add_test(search_intrusive_heap_test unit SOURCES intrusive_heap_test.cc LIBS sgplan::search)
