# afMedicalVolume: NIfTI-1/2 reading and DICOM stack geometry, free of VTK and ITK. (The DICOM header
# scan both readers use is afDicom, in Readers/Common/Core/.)
find_package(ZLIB REQUIRED)
angiofusion_add_core(afMedicalVolume
  SOURCES afNifti.cxx afSliceGeometry.cxx
  PUBLIC afCommon
  PRIVATE ZLIB::ZLIB
  TESTS Testing/TestNifti.cxx Testing/TestSliceGeometry.cxx
  TEST_LIBRARIES ZLIB::ZLIB)
