fgc_add_test(test_util SOURCES test_util.cpp LIBS fgc::model)
