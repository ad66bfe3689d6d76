# afCamera: an angiogram's projection from markers (DLT, refinement, camera models, uncertainty).
add_library(afCamera STATIC afCameraCalibration.cxx afCameraModelSelection.cxx
  afCameraRefinement.cxx)
target_include_directories(afCamera PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afCamera PUBLIC afCommon)
target_compile_options(afCamera PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afCameraTests Testing/TestCameraCalibration.cxx Testing/TestCameraModelSelection.cxx)
  target_link_libraries(afCameraTests PRIVATE afCamera GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afCameraTests DISCOVERY_TIMEOUT 60)
endif ()
