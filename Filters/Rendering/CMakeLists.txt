# AngioFusion::Rendering: "Perspective Pyramid" (the volume warped into an angiogram's viewing
# pyramid) and "Over Projection" (the pyramid composited into the angiogram's pixels). Core in
# Core/.
vtk_module_add_module(AngioFusion::Rendering
  CLASSES vtkAFPerspectivePyramid vtkAFOverProjection
  SOURCES vtkAFRenderingCamera.cxx
  PRIVATE_HEADERS vtkAFRenderingCamera.h)
vtk_module_link(AngioFusion::Rendering PRIVATE afRendering afResample afCommon)
