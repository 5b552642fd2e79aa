ss_add_test(test_model_info_cli SOURCES model_info_cli_test.cpp LIBS nlohmann_json::nlohmann_json)
ss_add_test(test_stiffness_cli SOURCES stiffness_cli_test.cpp LIBS ss_stiffness ss_rig nlohmann_json::nlohmann_json)
ss_add_test(test_protocol_cli SOURCES protocol_cli_test.cpp LIBS ss_optimize nlohmann_json::nlohmann_json)
# Hundreds of bad inputs through the binary (a few minutes).
ss_add_test(test_hostile_input_cli SOURCES hostile_input_cli_test.cpp LABELS slow)
ss_add_test(test_export_cli SOURCES export_cli_test.cpp LIBS ss_motion_file ss_model ss_results ss_execute_test_fixture)
