# afMedicalVolume: NIfTI-1/2 reading and DICOM stack geometry, free of VTK and ITK.
find_package(ZLIB REQUIRED)
angiofusion_add_core(afMedicalVolume
  SOURCES afNifti.cxx afDicomScan.cxx afSliceGeometry.cxx
  PUBLIC afCommon
  PRIVATE ZLIB::ZLIB
  TESTS Testing/TestDicomScan.cxx Testing/TestNifti.cxx Testing/TestSliceGeometry.cxx
  TEST_LIBRARIES ZLIB::ZLIB)
