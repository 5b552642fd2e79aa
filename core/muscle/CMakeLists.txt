# Thelen 2003 musculotendon model and the SRS spring as pure math (no Simbody).
add_library(ss_muscle STATIC thelen2003.cpp srs.cpp bracketed_newton.cpp)
target_link_libraries(ss_muscle PUBLIC ss_model PRIVATE fmt::fmt)
