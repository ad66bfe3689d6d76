# What the Medical Volume Reader and the Angiogram Reader share: the core afDicom (Core/, free of
# VTK and ITK) and afDicomItk, a bridge file of theirs: DICOM attribute values from ITK's GDCM
# dictionary, trimmed by afDicom's rule. afDicomItk includes ITK, so it is no core; it holds no
# VTK class either, so it is a plain static library that both reader modules link.
add_subdirectory(Core)

add_library(afDicomItk STATIC afDicomTag.cxx)
target_include_directories(afDicomItk PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}" ${ITK_INCLUDE_DIRS})
target_link_libraries(afDicomItk PUBLIC afDicom ${ITK_LIBRARIES})
target_compile_options(afDicomItk PRIVATE -Wall -Wextra)
