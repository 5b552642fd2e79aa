# Standing equilibrium and static optimisation (Ipopt).
add_library(ss_optimize STATIC standing_equilibrium.cpp static_problem.cpp static_optimization.cpp posture_optimisation.cpp)
target_link_libraries(ss_optimize PUBLIC ss_simulate ss_stiffness PRIVATE Eigen3::Eigen fmt::fmt PkgConfig::IPOPT)
