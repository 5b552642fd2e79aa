ss_add_test(test_model_reader SOURCES osim_reader_test.cpp LIBS ss_model)
