# afPhantom: the analytic stereotactic phantom (scene, simulated CT/MR acquisition, simulated
# angiograms), free of VTK so that it stays independent of everything it is used to test.
angiofusion_add_core(afPhantom
  SOURCES afAnalyticShapes.cxx afPhantomAngiograms.cxx afPhantomScene.cxx afPhantomVolume.cxx
  PUBLIC afCommon
  TESTS
    Testing/TestAnalyticShapes.cxx
    Testing/TestPhantomAngiograms.cxx
    Testing/TestPhantomScene.cxx
    Testing/TestPhantomVolume.cxx)
