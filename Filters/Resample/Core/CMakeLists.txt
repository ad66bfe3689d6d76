# afResample: separable resampling kernels shared by gantry-tilt correction and isotropic resampling,
# and affine resampling into another grid (registration overlay).
angiofusion_add_core(afResample
  SOURCES afResample.cxx afVolumeResampling.cxx afAffineResample.cxx
  PUBLIC afCommon
  TESTS Testing/TestResample.cxx Testing/TestAffineResample.cxx)
