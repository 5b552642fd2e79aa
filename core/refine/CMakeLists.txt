# Adaptive refinement of the displacement axis: pure arithmetic on S(D) samples,
# shared by the runner (which points to simulate next) and the store (the
# margins and refined overall stability it derives from the tasks table).
add_library(ss_refine STATIC displacement_refinement.cpp overall_stability.cpp recorded_profile.cpp)
target_link_libraries(ss_refine PUBLIC stancesweep_flags)
