# AngioFusion's fuzz harnesses: libFuzzer targets for every parser the project wrote, built with
# clang from the VTK-free cores only (no ParaView, VTK or ITK), under AddressSanitizer and
# UndefinedBehaviorSanitizer. A project of its own, configured by Testing/Fuzz/run_fuzz.sh (which
# `./run fuzz` and the Fuzz.* ctest tests call):
#   cmake -S Testing/Fuzz -B build/fuzz -G Ninja -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14
cmake_minimum_required(VERSION 3.16)
project(AngioFusionFuzz LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if (NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "The fuzz harnesses need clang (libFuzzer); configure with "
    "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
endif ()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.9 REQUIRED)
find_package(ZLIB REQUIRED)

# Every object is instrumented for coverage and checked by both sanitizers; an undefined-behaviour
# report stops the run like a crash, so that libFuzzer keeps the input that caused it.
set(sanitizers address,undefined)
add_compile_options(-g -O1 -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,${sanitizers}
  -fno-sanitize-recover=all)
add_link_options(-fsanitize=${sanitizers})

# The cores' own CMakeLists.txt files, with angiofusion_add_core reduced to their libraries.
set(BUILD_TESTING OFF)
function (angiofusion_add_core name)
  cmake_parse_arguments(PARSE_ARGV 1 core "" "" "SOURCES;PUBLIC;PRIVATE;TESTS;TEST_LIBRARIES")
  add_library(${name} STATIC ${core_SOURCES})
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PUBLIC ${core_PUBLIC} PRIVATE ${core_PRIVATE})
endfunction ()
set(root "${CMAKE_CURRENT_SOURCE_DIR}/../..")
add_subdirectory("${root}/Filters/Common/Core" cores/common)
add_subdirectory("${root}/Readers/Common/Core" cores/dicom)
add_subdirectory("${root}/Readers/MedicalVolume/Core" cores/medicalvolume)
add_subdirectory("${root}/Readers/Angiogram/Core" cores/angiogram)

# One executable per parser: fuzz_<name> from fuzz_<name>.cxx, linked with the core it exercises.
function (angiofusion_add_fuzzer name)
  add_executable(fuzz_${name} fuzz_${name}.cxx)
  target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
endfunction ()
angiofusion_add_fuzzer(nifti_header afMedicalVolume)
angiofusion_add_fuzzer(nifti_file afMedicalVolume)
angiofusion_add_fuzzer(dicom_scan afDicom)
angiofusion_add_fuzzer(slice_geometry afMedicalVolume)
angiofusion_add_fuzzer(angiogram_metadata afAngiogram)
angiofusion_add_fuzzer(png_check afAngiogram)
angiofusion_add_fuzzer(tiff_check afAngiogram)
angiofusion_add_fuzzer(fiducial_file afAngiogram)
angiofusion_add_fuzzer(frame_model afCommon)
