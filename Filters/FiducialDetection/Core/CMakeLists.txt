# afFiducialDetection: pellets of a frame's DSA plates in an angiogram (blob detection, labelling by
# the frame model, verification by the DLT).
add_library(afFiducialDetection STATIC
  afBlobDetection.cxx
  afImageFilters.cxx
  afFiducialDetection.cxx
  afOrientationPrior.cxx
  afPelletHypotheses.cxx
  afPelletMatching.cxx)
target_include_directories(afFiducialDetection PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afFiducialDetection PUBLIC afCamera afCommon)
target_compile_options(afFiducialDetection PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afFiducialDetectionTests
    Testing/TestBlobDetection.cxx
    Testing/TestPelletMatching.cxx)
  target_link_libraries(afFiducialDetectionTests PRIVATE afFiducialDetection GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afFiducialDetectionTests DISCOVERY_TIMEOUT 60)
endif ()
