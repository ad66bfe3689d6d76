# AngioFusion::Resample: "Gantry Tilt Correction", "Isotropic Resample" and "Resample With
# Transform". Core in Core/.
vtk_module_add_module(AngioFusion::Resample
  CLASSES vtkAFGantryTiltCorrection vtkAFIsotropicResample vtkAFTransformResample)
vtk_module_link(AngioFusion::Resample PRIVATE afResample afCommon)
