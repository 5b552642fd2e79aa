ss_add_test(test_plan SOURCES plan_test.cpp LIBS ss_spec)
