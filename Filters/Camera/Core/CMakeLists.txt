# afCamera: an angiogram's projection from markers (the DLT, the robust search, refinement, camera
# models, the fit and its uncertainty).
angiofusion_add_core(afCamera
  SOURCES afCameraCalibration.cxx afCameraModelSelection.cxx afCameraRefinement.cxx
    afProjectionDLT.cxx afRobustInliers.cxx
  PUBLIC afCommon
  TESTS Testing/TestCameraCalibration.cxx Testing/TestCameraModelSelection.cxx)
