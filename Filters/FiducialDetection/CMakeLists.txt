# AngioFusion::FiducialDetection: "Angiogram Fiducial Detection". Core in Core/.
vtk_module_add_module(AngioFusion::FiducialDetection
  CLASSES vtkAFAngiogramFiducialDetection
  SOURCES vtkAFAngiogramPixels.cxx
  PRIVATE_HEADERS vtkAFAngiogramPixels.h)
vtk_module_link(AngioFusion::FiducialDetection PRIVATE afFiducialDetection afCamera afCommon)
