# Thelen 2003 musculotendon model, the SRS spring and short-range stiffness on the Hill muscle as pure math (no Simbody).
add_library(ss_muscle STATIC thelen2003.cpp srs.cpp hill_srs.cpp bracketed_newton.cpp)
target_link_libraries(ss_muscle PUBLIC ss_model PRIVATE fmt::fmt)
