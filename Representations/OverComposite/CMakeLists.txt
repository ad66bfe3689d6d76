# AngioFusion::OverComposite: the "Over Composite" representation of a perspective pyramid in the
# render view (its compositing is Over Projection's, in Filters/Rendering).
# Its own geometry (the pyramid cut by the view's near plane) is the core in Core/.
vtk_module_add_module(AngioFusion::OverComposite
  CLASSES vtkAFOverCompositeRepresentation
  SOURCES vtkAFMarchedView.cxx vtkAFOverCompositeFreeCamera.cxx vtkAFSharedMarch.cxx
  PRIVATE_HEADERS vtkAFMarchedView.h vtkAFSharedMarch.h)
vtk_module_link(AngioFusion::OverComposite PRIVATE afOverComposite afRendering afResample afCommon)
