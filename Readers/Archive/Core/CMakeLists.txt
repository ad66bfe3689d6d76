# afArchive: what a DICOM archive is asked (AE titles, UIDs, dates, wildcards, QIDO-RS URLs), the
# DICOMweb payloads (DICOM JSON, multipart/related) and the atomic series cache, free of VTK,
# ITK, DCMTK and libcurl.
add_library(afArchive STATIC
  afArchiveCache.cxx
  afArchiveQuery.cxx
  afDicomWeb.cxx)
target_include_directories(afArchive PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afArchive PRIVATE nlohmann_json::nlohmann_json)
target_compile_options(afArchive PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afArchiveTests
    Testing/TestArchiveCache.cxx
    Testing/TestArchiveQuery.cxx
    Testing/TestDicomWeb.cxx)
  target_link_libraries(afArchiveTests PRIVATE afArchive GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afArchiveTests DISCOVERY_TIMEOUT 60)
endif ()
