# afCamera: an angiogram's projection from markers (DLT, refinement, camera models, uncertainty).
angiofusion_add_core(afCamera
  SOURCES afCameraCalibration.cxx afCameraModelSelection.cxx afCameraRefinement.cxx
  PUBLIC afCommon
  TESTS Testing/TestCameraCalibration.cxx Testing/TestCameraModelSelection.cxx)
