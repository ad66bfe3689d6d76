# VTK-level tests: the plugin's classes driven through the VTK pipeline, without ParaView.
add_executable(AngioFusionVTKTests
  TestPyramidRecord.cxx
  TestRequestGuard.cxx
  TestStereotacticPhantom.cxx
  TestTransferTable.cxx)
target_link_libraries(AngioFusionVTKTests PRIVATE
  AngioFusion::Common
  AngioFusion::Phantom
  AngioFusion::Resample
  AngioFusion::Angiogram
  AngioFusion::Rendering
  VTK::CommonCore
  VTK::CommonDataModel
  VTK::CommonExecutionModel
  VTK::RenderingCore
  afCommon
  afRendering
  GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(AngioFusionVTKTests DISCOVERY_TIMEOUT 60)
