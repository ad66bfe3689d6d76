# afRendering: the perspective viewing pyramid of an angiogram's camera, the over-operator
# compositing that renders it, and the fusion of the rendering with the angiogram.
angiofusion_add_core(afRendering
  SOURCES
    afPerspectivePyramid.cxx
    afAvx2.cxx
    afCubicSlices.cxx
    afOverCompositing.cxx
    afCompositeRows.cxx
    afMatte.cxx
    afPlainCompositing.cxx
    afRenderingPSF.cxx
    afPsfAnalysis.cxx
    afMaterialClassification.cxx
    afFusion.cxx
    afVolumeGradients.cxx
    afKeptSamples.cxx
    afRayMarching.cxx
    afDepthSegments.cxx
    afRayMarchingShaded.cxx
    afBrickMap.cxx
    afShading.cxx
    afShadedLanes.cxx
  PUBLIC afResample afCommon
  TESTS
    Testing/TestPerspectivePyramid.cxx
    Testing/TestOverCompositing.cxx
    Testing/TestNonFiniteSamples.cxx
    Testing/TestFusion.cxx
    Testing/TestRenderingPSF.cxx
    Testing/TestPlainCompositing.cxx
    Testing/TestAntialiasing.cxx
    Testing/TestRayMarching.cxx
    Testing/TestDepthSegments.cxx
    Testing/TestMatte.cxx
    Testing/TestMaterialTables.cxx)
