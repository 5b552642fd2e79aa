ss_add_test(test_wrap SOURCES wrap_cylinder_test.cpp wrap_sphere_test.cpp wrap_ellipsoid_test.cpp wrap_path_test.cpp
            LIBS ss_path)
ss_add_test(test_wrap_arm26 SOURCES wrap_arm26_test.cpp LIBS ss_path)
ss_add_test(test_geometry_path SOURCES geometry_path_test.cpp LIBS ss_path)
