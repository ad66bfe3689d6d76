cmake_minimum_required(VERSION 3.16)
project(AngioFusion VERSION 0.1.0 LANGUAGES C CXX)

# AngioFusion: a ParaView 5.11 plugin that renders tomographic volumes in the perspective geometry of
# X-ray angiograms. See README.md for the layout rule and the two commands that build and test it.

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()

# The plugin must be a shared library: pvpython cannot load a static archive.
set(BUILD_SHARED_LIBS ON CACHE BOOL "Build shared libraries (required by ParaView plugins)" FORCE)
option(BUILD_TESTING "Build the AngioFusion tests" ON)

include(GNUInstallDirs)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")

find_package(ParaView 5.11 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
# ITK's components are named one by one: its HDF5 and MINC IO modules link serial HDF5, which must not
# meet ParaView's MPI HDF5 in one process.
find_package(ITK 5.2 REQUIRED COMPONENTS
  ITKCommon ITKImageGrid ITKImageFunction ITKSmoothing ITKIOImageBase ITKIOGDCM ITKIONIFTI)
# The DICOM Archive source: DCMTK's network module (C-ECHO, C-FIND, C-GET) and libcurl (DICOMweb).
# ITK here links GDCM, not DCMTK, so DCMTK enters the process only through this module.
find_package(DCMTK 3.6 REQUIRED CONFIG)
find_package(CURL REQUIRED)
message(STATUS "AngioFusion: ParaView ${ParaView_VERSION}, ITK ${ITK_VERSION}, Eigen ${Eigen3_VERSION}")

if (BUILD_TESTING)
  include(CTest)
  find_package(GTest REQUIRED)
endif ()

# angiofusion_add_core(<name> SOURCES ... [PUBLIC ...] [PRIVATE ...] [TESTS ...] [TEST_LIBRARIES ...])
# One VTK-free core library (a static library of namespace af, its folder on the include path, our
# warnings) and, with BUILD_TESTING, its GoogleTest executable <name>Tests run by ctest.
function (angiofusion_add_core name)
  cmake_parse_arguments(PARSE_ARGV 1 core "" "" "SOURCES;PUBLIC;PRIVATE;TESTS;TEST_LIBRARIES")
  add_library(${name} STATIC ${core_SOURCES})
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PUBLIC ${core_PUBLIC} PRIVATE ${core_PRIVATE})
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  if (BUILD_TESTING AND core_TESTS)
    add_executable(${name}Tests ${core_TESTS})
    target_link_libraries(${name}Tests PRIVATE ${name} ${core_TEST_LIBRARIES} GTest::gtest_main)
    include(GoogleTest)
    gtest_discover_tests(${name}Tests DISCOVERY_TIMEOUT 60)
  endif ()
endfunction ()

# VTK-free cores (namespace af). They come first so the plugin's modules and the tests can link them.
add_subdirectory(Filters/Common/Core)
add_subdirectory(Filters/Phantom/Core)
# Readers/Common: the readers' shared DICOM core (afDicom) and their shared ITK bridge (afDicomItk).
add_subdirectory(Readers/Common)
add_subdirectory(Readers/MedicalVolume/Core)
add_subdirectory(Readers/Angiogram/Core)
add_subdirectory(Readers/Archive/Core)
add_subdirectory(Filters/Resample/Core)
add_subdirectory(Filters/Registration/Core)
add_subdirectory(Filters/Localization/Core)
add_subdirectory(Filters/Triangulation/Core)
add_subdirectory(Filters/Camera/Core)
add_subdirectory(Filters/FiducialDetection/Core)
add_subdirectory(Filters/Rendering/Core)
add_subdirectory(Representations/OverComposite/Core)
add_subdirectory(Filters/Planning/Core)

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  REQUIRES_MODULES required_modules
  ENABLE_BY_DEFAULT ON)
foreach (module IN LISTS required_modules)
  if (NOT TARGET "${module}")
    message(FATAL_ERROR "AngioFusion needs the ParaView module ${module}, which this ParaView lacks.")
  endif ()
endforeach ()

paraview_plugin_build(
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
  PLUGINS ${plugins})

if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
