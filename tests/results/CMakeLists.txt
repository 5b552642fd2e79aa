# Tests of the HDF5 results store (results/), its CLI commands and the Python reader.
add_library(ss_results_test_fixture STATIC store_fixture.cpp)
target_link_libraries(ss_results_test_fixture PUBLIC ss_results stancesweep_flags PRIVATE fmt::fmt)

ss_add_test(test_results_store_roundtrip SOURCES store_roundtrip_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5)
ss_add_test(test_results_store_extend SOURCES store_extend_test.cpp LIBS ss_results_test_fixture)
ss_add_test(test_results_store_durability SOURCES store_durability_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5)
ss_add_test(test_results_store_validation SOURCES store_validation_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5)
ss_add_test(test_results_store_checksum SOURCES store_checksum_test.cpp LIBS stancesweep_hdf5)
ss_add_test(test_results_store_filesystem SOURCES store_filesystem_test.cpp LIBS ss_results_test_fixture)
ss_add_test(test_results_query SOURCES query_test.cpp LIBS ss_results nlohmann_json::nlohmann_json)
ss_add_test(test_results_python_reader SOURCES python_reader_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5
            nlohmann_json::nlohmann_json)
ss_add_test(test_results_cli SOURCES store_cli_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5 nlohmann_json::nlohmann_json)
ss_add_test(test_results_store_concurrency SOURCES store_concurrency_test.cpp LIBS ss_results_test_fixture Threads::Threads
            LABELS concurrency)
ss_add_test(test_results_layout_doc SOURCES layout_doc_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5)

add_subdirectory(report)
ss_add_test(test_results_store_format SOURCES store_format_test.cpp LIBS ss_results)
ss_add_test(test_results_store_summary SOURCES store_summary_test.cpp LIBS ss_results_test_fixture stancesweep_hdf5)

# pip installs tools/python offline; the installed module reads a store a dry sweep wrote
# and its plot_* functions draw that store with matplotlib.
add_test(NAME test_results_python_package COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/python_package_test.sh $<TARGET_FILE:stancesweep>
                                                   ${PROJECT_SOURCE_DIR})
