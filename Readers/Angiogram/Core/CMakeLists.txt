# afAngiogram: an angiogram's acquisition metadata (DICOM attributes, JSON sidecar), the PNG and
# TIFF checks that guard libpng and libtiff, whether a PNG or TIFF header says greyscale, and
# labelled point files (CSV, 3D Slicer .fcsv and .mrk.json), free of VTK and ITK.
find_package(ZLIB REQUIRED)
angiofusion_add_core(afAngiogram
  SOURCES afAngiogramMetadata.cxx afFiducialFile.cxx afPngCheck.cxx afRasterKind.cxx afTiffCheck.cxx
  PUBLIC afCommon
  PRIVATE nlohmann_json::nlohmann_json ZLIB::ZLIB
  TESTS Testing/TestAngiogramMetadata.cxx Testing/TestFiducialFile.cxx Testing/TestPngCheck.cxx
    Testing/TestRasterKind.cxx Testing/TestTiffCheck.cxx
  TEST_LIBRARIES ZLIB::ZLIB)
