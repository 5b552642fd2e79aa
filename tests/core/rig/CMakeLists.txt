ss_add_test(test_rig SOURCES stance_rig_test.cpp LIBS ss_rig)
