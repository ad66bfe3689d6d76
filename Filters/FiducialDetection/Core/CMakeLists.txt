# afFiducialDetection: pellets of a frame's DSA plates in an angiogram (blob detection, labelling by
# the frame model, verification by the DLT).
angiofusion_add_core(afFiducialDetection
  SOURCES
    afBlobDetection.cxx
    afImageFilters.cxx
    afFiducialDetection.cxx
    afOrientationPrior.cxx
    afPelletHypotheses.cxx
    afPelletMatching.cxx
  PUBLIC afCamera afCommon
  TESTS Testing/TestBlobDetection.cxx Testing/TestPelletMatching.cxx)
