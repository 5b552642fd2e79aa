ss_add_test(test_model_reader SOURCES osim_reader_test.cpp functions_test.cpp LIBS ss_model)
ss_add_test(test_model_writer SOURCES osim_writer_test.cpp LIBS ss_model)
target_compile_definitions(test_model_writer PRIVATE STANCESWEEP_BUNDLE_MODEL="$<TARGET_FILE:bundle_model>")
add_dependencies(test_model_writer bundle_model)
