# VTK-level tests: the plugin's classes driven through the VTK pipeline, without ParaView.
add_executable(AngioFusionVTKTests
  TestStereotacticPhantom.cxx)
target_link_libraries(AngioFusionVTKTests PRIVATE
  AngioFusion::Phantom
  VTK::CommonCore
  VTK::CommonDataModel
  VTK::CommonExecutionModel
  afCommon
  GTest::gtest_main)
include(GoogleTest)
gtest_discover_tests(AngioFusionVTKTests DISCOVERY_TIMEOUT 60)
