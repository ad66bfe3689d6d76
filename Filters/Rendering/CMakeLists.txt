# AngioFusion::Rendering: "Perspective Pyramid" (the volume warped into an angiogram's viewing
# pyramid). Core in Core/.
vtk_module_add_module(AngioFusion::Rendering
  CLASSES vtkAFPerspectivePyramid
  SOURCES vtkAFRenderingCamera.cxx
  PRIVATE_HEADERS vtkAFRenderingCamera.h)
vtk_module_link(AngioFusion::Rendering PRIVATE afRendering afResample afCommon)
