ss_add_test(test_spec_axis SOURCES axis_test.cpp LIBS ss_spec)
ss_add_test(test_spec_did_you_mean SOURCES did_you_mean_test.cpp LIBS ss_spec)
ss_add_test(test_spec_sha256 SOURCES sha256_test.cpp LIBS ss_spec)
ss_add_test(test_spec_canonical_toml SOURCES canonical_toml_test.cpp LIBS ss_spec)
ss_add_test(test_spec_reader SOURCES spec_reader_test.cpp LIBS ss_spec)
ss_add_test(test_spec_examples SOURCES examples_test.cpp LIBS ss_spec)
# Runs tests/runner/spec/schema_check.py with Debian's /usr/bin/python3 (python3-jsonschema).
ss_add_test(test_spec_schema SOURCES schema_test.cpp LIBS ss_spec)
ss_add_test(test_validate_cli SOURCES validate_cli_test.cpp)
