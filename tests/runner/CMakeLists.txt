ss_add_test(test_cli SOURCES cli_test.cpp)
add_subdirectory(spec)
add_subdirectory(plan)
add_subdirectory(cli)
