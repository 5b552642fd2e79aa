# Tests of the study report (results/report/, runner/cli/report.cpp): real
# stores written through results::Store, the real binary, headless Chromium.
add_library(ss_report_test_fixture STATIC report_fixture.cpp report_page.cpp)
target_link_libraries(ss_report_test_fixture PUBLIC ss_results ss_spec ss_model ss_test_support nlohmann_json::nlohmann_json
                      PRIVATE ss_study ss_rig fmt::fmt)

ss_add_test(test_results_report_line_plot SOURCES line_plot_test.cpp report_page.cpp LIBS ss_report nlohmann_json::nlohmann_json)
ss_add_test(test_results_report_data SOURCES report_data_test.cpp LIBS ss_report_test_fixture)
ss_add_test(test_results_report_level_diagnostics SOURCES level_diagnostics_test.cpp LIBS ss_report)
ss_add_test(test_results_report_cli SOURCES report_cli_test.cpp LIBS ss_report_test_fixture)
# The screenshot decoder inflates PNG data with zlib (zlib1g-dev, which libhdf5-dev depends on).
find_package(ZLIB REQUIRED)
ss_add_test(test_results_report_browser SOURCES report_browser_test.cpp headless_chromium.cpp png_image.cpp
            LIBS ss_report_test_fixture ZLIB::ZLIB)
ss_add_test(test_results_report_size SOURCES report_size_test.cpp LIBS ss_report_test_fixture)
ss_add_test(test_results_report_axes SOURCES report_axes_test.cpp LIBS ss_report_test_fixture ss_report)
ss_add_test(test_results_report_muscle_pairs SOURCES muscle_pairs_test.cpp LIBS ss_report)
ss_add_test(test_results_report_stored_groups SOURCES stored_groups_test.cpp LIBS ss_report)
ss_add_test(test_results_report_posture SOURCES posture_table_test.cpp LIBS ss_report_test_fixture ss_report stancesweep_hdf5)
