# afPhantom: the analytic stereotactic phantom (scene, simulated CT/MR acquisition, simulated
# angiograms), free of VTK so that it stays independent of everything it is used to test.
add_library(afPhantom STATIC
  afAnalyticShapes.cxx
  afPhantomAngiograms.cxx
  afPhantomScene.cxx
  afPhantomVolume.cxx)
target_include_directories(afPhantom PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afPhantom PUBLIC afCommon)
target_compile_options(afPhantom PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afPhantomTests
    Testing/TestAnalyticShapes.cxx
    Testing/TestPhantomAngiograms.cxx
    Testing/TestPhantomScene.cxx
    Testing/TestPhantomVolume.cxx)
  target_link_libraries(afPhantomTests PRIVATE afPhantom GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afPhantomTests DISCOVERY_TIMEOUT 60)
endif ()
