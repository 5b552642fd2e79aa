# Force elements other than muscles: foot contact, coordinate limits, bushings.
add_library(ss_forces STATIC sphere_plane_contact.cpp coordinate_limit.cpp bushing.cpp joint_torques.cpp)
target_link_libraries(ss_forces PUBLIC stancesweep_simbody stancesweep_flags)
