# VTK-level and pvpython tests. Core tests live next to their cores (Filters/*/Core/Testing).
add_subdirectory(Cxx)
add_subdirectory(Python)

# The tree is what Documentation/Architecture.md says (layers, modules, field names).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layout.MatchesTheDocumentation
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/layout_check.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(Layout.MatchesTheDocumentation PROPERTIES TIMEOUT 60 LABELS "layout")
