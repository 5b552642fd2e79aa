# Standing equilibrium and static optimisation (Ipopt).
add_library(ss_optimize STATIC standing_equilibrium.cpp)
target_link_libraries(ss_optimize PUBLIC ss_simulate PRIVATE Eigen3::Eigen fmt::fmt)
