# AngioFusion::Archive: the "DICOM Archive" source. Its network bridge (afDimseClient.cxx through
# DCMTK's DcmSCU, afDicomWebClient.cxx through libcurl) feeds the core in Core/ (queries, DICOMweb
# payloads, the atomic cache); the Medical Volume and Angiogram readers read what it retrieves.
vtk_module_add_module(AngioFusion::Archive
  CLASSES vtkAFDICOMArchive
  PRIVATE_HEADERS afArchiveClient.h
  SOURCES afDimseClient.cxx afDicomWebClient.cxx)
vtk_module_link(AngioFusion::Archive PRIVATE afArchive DCMTK::dcmnet DCMTK::dcmdata CURL::libcurl)
