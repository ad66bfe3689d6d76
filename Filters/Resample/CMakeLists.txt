# AngioFusion::Resample: "Gantry Tilt Correction" and "Isotropic Resample". Core in Core/.
vtk_module_add_module(AngioFusion::Resample
  CLASSES vtkAFGantryTiltCorrection vtkAFIsotropicResample
  PRIVATE_HEADERS vtkAFImageInput.h
  SOURCES vtkAFImageInput.cxx)
vtk_module_link(AngioFusion::Resample PRIVATE afResample afCommon)
