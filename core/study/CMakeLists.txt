# The compiled study (core/study/study.h): the stance study and its dry stand-in.
add_library(ss_study STATIC dry_study.cpp muscle_groups.cpp stance_study.cpp)
target_link_libraries(ss_study PUBLIC ss_model stancesweep_flags PRIVATE ss_optimize ss_simulate ss_rig ss_path stancesweep_simbody fmt::fmt)
