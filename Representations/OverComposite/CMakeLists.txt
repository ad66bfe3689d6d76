# AngioFusion::OverComposite: the "Over Composite" representation of a perspective pyramid in the
# render view (its compositing is Over Projection's, in Filters/Rendering).
vtk_module_add_module(AngioFusion::OverComposite
  CLASSES vtkAFOverCompositeRepresentation
  SOURCES vtkAFMarchedView.cxx
  PRIVATE_HEADERS vtkAFMarchedView.h)
vtk_module_link(AngioFusion::OverComposite PRIVATE afRendering afResample afCommon)
