# The science: model import and assembly, muscles, rig, stiffness, optimisation,
# simulation and metrics. Nothing here knows about files of results or threads.
add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(multibody)
add_subdirectory(forces)
add_subdirectory(muscle)
add_subdirectory(path)
add_subdirectory(stiffness)
add_subdirectory(rig)
add_subdirectory(musculature)
add_subdirectory(control)
add_subdirectory(simulate)
add_subdirectory(optimize)
