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

# Sources > Stereotaxy lists the readers through their twins without a ReaderFactory hint (see
# Readers.xml): the same definitions, their names without the "AF" prefix, or with "FromMenu"
# appended where there is no prefix.
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/Readers.xml" reader_definitions)
string(REGEX REPLACE "<ReaderFactory[^>]*/>" "" reader_menus "${reader_definitions}")
string(REGEX REPLACE "<SourceProxy name=\"([B-Z][A-Za-z]*Reader|A[a-z][A-Za-z]*Reader)\""
  "<SourceProxy name=\"\\1FromMenu\"" reader_menus "${reader_menus}")
string(REGEX REPLACE "<SourceProxy name=\"AF([A-Za-z]+Reader)\"" "<SourceProxy name=\"\\1\""
  reader_menus "${reader_menus}")
file(CONFIGURE OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/ReaderMenus.xml" CONTENT "${reader_menus}" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS Readers.xml)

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
  SOURCES vtkAFDisplayDefaults.cxx
  SERVER_MANAGER_XML
    Angiograms.xml
    Archive.xml
    Filters.xml
    Planning.xml
    Readers.xml
    "${CMAKE_CURRENT_BINARY_DIR}/ReaderMenus.xml"
    Rendering.xml
    Representations.xml
    Sources.xml
    Views.xml)
# vtkAFDisplayDefaults.cxx registers colour-map defaults in ParaView's settings.
target_link_libraries(AngioFusion PRIVATE ParaView::RemotingServerManager)
