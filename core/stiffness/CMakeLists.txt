# Joint stiffness (method.md 4): the quasi-static muscle with its activation derivatives,
# analytical and numerical muscle joint stiffness, and numerical stiffness of any Simbody
# force elements (the verification models).
add_library(ss_stiffness STATIC
  curve_curvature.cpp quasi_static_muscle.cpp path_stiffness.cpp joint_stiffness.cpp force_stiffness.cpp)
target_link_libraries(ss_stiffness PUBLIC ss_muscle ss_path stancesweep_simbody stancesweep_flags PRIVATE fmt::fmt)
