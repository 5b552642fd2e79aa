# The compiled study's own science (core/study/): the muscle grouping on gait2354.
ss_add_test(test_study_muscle_groups SOURCES muscle_groups_test.cpp LIBS ss_study ss_rig ss_path ss_model)
