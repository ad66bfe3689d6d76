# The AngioFusion plugin: one shared library holding every module and every proxy definition.
set(module_files
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Camera/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Common/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/FiducialDetection/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Localization/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Phantom/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Planning/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Registration/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Rendering/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Resample/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Filters/Triangulation/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Readers/Angiogram/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Readers/Archive/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Representations/OverComposite/vtk.module"
  "${CMAKE_CURRENT_SOURCE_DIR}/../Readers/MedicalVolume/vtk.module")

paraview_add_plugin(AngioFusion
  REQUIRED_ON_SERVER REQUIRED_ON_CLIENT
  VERSION "${PROJECT_VERSION}"
  MODULES AngioFusion::Common AngioFusion::Phantom AngioFusion::MedicalVolume
    AngioFusion::Registration AngioFusion::Resample AngioFusion::Localization
    AngioFusion::FiducialDetection
    AngioFusion::Triangulation AngioFusion::Camera
    AngioFusion::Angiogram AngioFusion::Rendering AngioFusion::OverComposite AngioFusion::Planning
    AngioFusion::Archive
  MODULE_FILES ${module_files}
  SERVER_MANAGER_XML
    Angiograms.xml
    Archive.xml
    Filters.xml
    Planning.xml
    Readers.xml
    Rendering.xml
    Representations.xml
    Sources.xml)
