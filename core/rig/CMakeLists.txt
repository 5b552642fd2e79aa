# The stance rig: support platform with prescribed motion, foot contact, bushings, limits.
add_library(ss_rig STATIC rig_settings.cpp stance_rig.cpp posture.cpp)
target_link_libraries(ss_rig PUBLIC ss_multibody ss_forces PRIVATE fmt::fmt)
