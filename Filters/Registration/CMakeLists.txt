# AngioFusion::Registration: "Landmark Registration". Core in Core/.
vtk_module_add_module(AngioFusion::Registration
  CLASSES vtkAFLandmarkRegistration)
vtk_module_link(AngioFusion::Registration PRIVATE afRegistration afCommon)
