# VTK-level and pvpython tests. Core tests live next to their cores (Filters/*/Core/Testing).
add_subdirectory(Cxx)
add_subdirectory(Python)
