# afRendering: the perspective viewing pyramid of an angiogram's camera, the over-operator
# compositing that renders it, and the fusion of the rendering with the angiogram.
add_library(afRendering STATIC afPerspectivePyramid.cxx afOverCompositing.cxx afPlainCompositing.cxx
  afRenderingPSF.cxx afPsfAnalysis.cxx
  afMaterialClassification.cxx afFusion.cxx afVolumeGradients.cxx afRayMarching.cxx afBrickMap.cxx afShading.cxx)
target_include_directories(afRendering PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(afRendering PUBLIC afResample afCommon)
target_compile_options(afRendering PRIVATE -Wall -Wextra)

if (BUILD_TESTING)
  add_executable(afRenderingTests Testing/TestPerspectivePyramid.cxx Testing/TestOverCompositing.cxx
    Testing/TestFusion.cxx Testing/TestRenderingPSF.cxx Testing/TestPlainCompositing.cxx
    Testing/TestAntialiasing.cxx Testing/TestRayMarching.cxx)
  target_link_libraries(afRenderingTests PRIVATE afRendering GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(afRenderingTests DISCOVERY_TIMEOUT 60)
endif ()
