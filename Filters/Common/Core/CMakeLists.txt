# afCommon: VTK-free geometry shared by every capability (rigid transforms, projection matrices,
# frame models). Frame models are JSON files under ../FrameModels; the ones shipped with the plugin are
# compiled in, so a model needs no file lookup at run time.
set(frame_model_dir "${CMAKE_CURRENT_SOURCE_DIR}/../FrameModels")
set(frame_model_names AngioFusionPhantom LeksellG BRW)
set(embedded_entries "")
foreach (model IN LISTS frame_model_names)
  set(model_file "${frame_model_dir}/${model}.json")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${model_file}")
  file(READ "${model_file}" model_json)
  string(FIND "${model_json}" ")afjson\"" bad_delimiter)
  if (NOT bad_delimiter EQUAL -1)
    message(FATAL_ERROR "${model_file} contains the raw-string delimiter )afjson\"")
  endif ()
  string(APPEND embedded_entries "  { \"${model}\", R\"afjson(${model_json})afjson\" },\n")
endforeach ()
configure_file(afEmbeddedFrameModels.h.in
  "${CMAKE_CURRENT_BINARY_DIR}/afEmbeddedFrameModels.h" @ONLY)

angiofusion_add_core(afCommon
  SOURCES
    afDetectorCamera.cxx afFrameModel.cxx afGridGeometry.cxx afProjection.cxx
    afPyramidGeometry.cxx afRigidTransform.cxx afText.cxx
  PUBLIC Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json
  TESTS
    Testing/TestDetectorCamera.cxx
    Testing/TestFrameModel.cxx
    Testing/TestProjection.cxx
    Testing/TestRigidTransform.cxx)
target_include_directories(afCommon PUBLIC "${CMAKE_CURRENT_BINARY_DIR}")
