# afMedicalVolume: NIfTI-1/2 reading and DICOM stack geometry, free of VTK and ITK.
find_package(ZLIB REQUIRED)
add_library(afMedicalVolume STATIC
  afNifti.cxx
  afDicomScan.cxx
  afSliceGeometry.cxx)
target_include_directories(afMedicalVolume PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afMedicalVolume PUBLIC afCommon PRIVATE ZLIB::ZLIB)
target_compile_options(afMedicalVolume PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afMedicalVolumeTests
    Testing/TestDicomScan.cxx
    Testing/TestNifti.cxx
    Testing/TestSliceGeometry.cxx)
  target_link_libraries(afMedicalVolumeTests PRIVATE afMedicalVolume ZLIB::ZLIB GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afMedicalVolumeTests DISCOVERY_TIMEOUT 60)
endif ()
