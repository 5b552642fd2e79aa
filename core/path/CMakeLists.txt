# Muscle paths: wrapping over cylinders, spheres and ellipsoids (wrap*.cpp) and
# path kinematics on an assembled model (geometry_path.cpp).
add_library(ss_path STATIC
  wrap_cylinder.cpp wrap_ellipsoid.cpp wrap_geometry.cpp wrap_line.cpp wrap_sphere.cpp wrapping.cpp
  geometry_path.cpp)
target_link_libraries(ss_path PUBLIC ss_model ss_multibody stancesweep_simbody)
