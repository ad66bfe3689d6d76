# AngioFusion::Angiogram: the "Angiogram Reader" (DICOM through ITK and GDCM, PNG and TIFF through
# VTK, a JSON sidecar through the core in Core/) and the "Fiducial Reader" (CSV, .fcsv, .mrk.json).
vtk_module_add_module(AngioFusion::Angiogram
  CLASSES vtkAFAngiogramReader vtkAFFiducialReader
  PRIVATE_HEADERS afAngiogramDicom.h
  SOURCES afAngiogramDicom.cxx)
# afDicomItk (Readers/Common/) brings the defensive DICOM header scan that guards GDCM and the tag
# helper, shared with the Medical Volume Reader.
vtk_module_link(AngioFusion::Angiogram PRIVATE afAngiogram afDicomItk ${ITK_LIBRARIES})
# GDCM's own headers (gdcmTrace.h) to keep its messages for ours.
vtk_module_include(AngioFusion::Angiogram PRIVATE ${ITK_INCLUDE_DIRS} ${ITKGDCM_INCLUDE_DIRS})
