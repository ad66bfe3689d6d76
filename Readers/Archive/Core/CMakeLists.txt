# afArchive: what a DICOM archive is asked (AE titles, UIDs, dates, wildcards, QIDO-RS URLs), the
# DICOMweb payloads (DICOM JSON, multipart/related) and the atomic series cache, free of VTK,
# ITK, DCMTK and libcurl.
angiofusion_add_core(afArchive
  SOURCES afArchiveCache.cxx afArchiveQuery.cxx afDicomWeb.cxx
  PRIVATE nlohmann_json::nlohmann_json
  TESTS Testing/TestArchiveCache.cxx Testing/TestArchiveQuery.cxx Testing/TestDicomWeb.cxx)
