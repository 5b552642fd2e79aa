add_subdirectory(model)
add_subdirectory(multibody)
add_subdirectory(forces)
add_subdirectory(rig)
