# afRegistration: closed-form point-pair registration with fiducial and target error prediction.
add_library(afRegistration STATIC afLandmarkRegistration.cxx)
target_include_directories(afRegistration PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afRegistration PUBLIC afCommon)
target_compile_options(afRegistration PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afRegistrationTests Testing/TestLandmarkRegistration.cxx)
  target_link_libraries(afRegistrationTests PRIVATE afRegistration GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afRegistrationTests DISCOVERY_TIMEOUT 60)
endif ()
