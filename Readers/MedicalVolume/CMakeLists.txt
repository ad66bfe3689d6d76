# AngioFusion::MedicalVolume: the "Medical Volume Reader" (NIfTI through the core in Core/, DICOM
# series through ITK and GDCM).
vtk_module_add_module(AngioFusion::MedicalVolume
  CLASSES vtkAFMedicalVolumeReader
  PRIVATE_HEADERS afDicomFiles.h afDicomSeries.h
  SOURCES afDicomFiles.cxx afDicomSeries.cxx)
# afDicomItk (Readers/Common/) brings the DICOM header scan and the tag helper both readers share.
vtk_module_link(AngioFusion::MedicalVolume PRIVATE afMedicalVolume afDicomItk ${ITK_LIBRARIES})
vtk_module_include(AngioFusion::MedicalVolume PRIVATE ${ITK_INCLUDE_DIRS})
