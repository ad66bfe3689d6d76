# VTK-level and pvpython tests. Core tests live next to their cores (Filters/*/Core/Testing).
add_subdirectory(Cxx)
add_subdirectory(Python)

# The tree is what Documentation/Architecture.md says (layers, modules, field names).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME Layout.MatchesTheDocumentation
  COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/layout_check.py" "${PROJECT_SOURCE_DIR}")
set_tests_properties(Layout.MatchesTheDocumentation PROPERTIES TIMEOUT 60 LABELS "layout")

# The parsers' fuzz harnesses (Testing/Fuzz: libFuzzer, ASan and UBSan, built with clang from the
# cores alone in <build>/fuzz): each runs 10 s on its seeds and what earlier runs found; a crash,
# a sanitizer report or a broken invariant fails its test. `./run fuzz` runs them a million times.
find_program(ANGIOFUSION_CLANGXX clang++-14)
if (ANGIOFUSION_CLANGXX)
  set(fuzz_script "${CMAKE_CURRENT_SOURCE_DIR}/Fuzz/run_fuzz.sh")
  add_test(NAME Fuzz.Build
    COMMAND "${fuzz_script}" --build-dir "${CMAKE_BINARY_DIR}/fuzz" --build-only)
  set_tests_properties(Fuzz.Build PROPERTIES FIXTURES_SETUP fuzz TIMEOUT 900 LABELS "fuzz")
  foreach (harness IN ITEMS nifti_header nifti_file dicom_scan slice_geometry angiogram_metadata
                            png_check tiff_check fiducial_file frame_model)
    add_test(NAME "Fuzz.${harness}"
      COMMAND "${fuzz_script}" --build-dir "${CMAKE_BINARY_DIR}/fuzz" --no-build --time 10
        "${harness}")
    set_tests_properties("Fuzz.${harness}" PROPERTIES
      FIXTURES_REQUIRED fuzz TIMEOUT 120 LABELS "fuzz")
  endforeach ()
else ()
  message(WARNING "clang++-14 not found: the fuzz harnesses are not run by ctest; "
                  "scripts/install-deps.sh installs clang-14 and libclang-rt-14-dev")
endif ()
