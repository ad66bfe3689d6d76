# AngioFusion::Phantom: the "Stereotactic Phantom" source. Its VTK-free core is in Core/.
vtk_module_add_module(AngioFusion::Phantom
  CLASSES vtkAFStereotacticPhantom)
vtk_module_link(AngioFusion::Phantom PRIVATE afPhantom)
