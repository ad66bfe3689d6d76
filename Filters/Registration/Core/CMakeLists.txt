# afRegistration: closed-form point-pair registration with fiducial and target error prediction.
angiofusion_add_core(afRegistration
  SOURCES afLandmarkRegistration.cxx
  PUBLIC afCommon
  TESTS Testing/TestLandmarkRegistration.cxx)
