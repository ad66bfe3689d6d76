# afLocalization: rod-section detection and N-localizer frame localisation (thesis 2.3.2).
add_library(afLocalization STATIC afFrameAcceptance.cxx afFrameLocalization.cxx afLocalizerAssignment.cxx
  afLocalizerTracks.cxx afRodDetection.cxx)
target_include_directories(afLocalization PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afLocalization PUBLIC afCommon afRegistration)
target_compile_options(afLocalization PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afLocalizationTests
    Testing/TestFrameAcceptance.cxx
    Testing/TestFrameLocalization.cxx
    Testing/TestFrameLocalizationVolume.cxx
    Testing/TestRodDetection.cxx)
  # The phantom core simulates the CT volumes the rods are found in.
  target_link_libraries(afLocalizationTests PRIVATE afLocalization afPhantom GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afLocalizationTests DISCOVERY_TIMEOUT 60)
endif ()
