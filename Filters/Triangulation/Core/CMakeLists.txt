# afTriangulation: one 3D point from its pixels in calibrated views (least-squares reprojection),
# with residuals, covariance and depth uncertainty.
angiofusion_add_core(afTriangulation
  SOURCES afTriangulation.cxx
  PUBLIC afCommon
  TESTS Testing/TestTriangulation.cxx)
