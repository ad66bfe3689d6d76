# AngioFusion::Rendering: "Perspective Pyramid" (the volume warped into an angiogram's viewing
# pyramid), "Over Projection" (the pyramid composited into the angiogram's pixels) and "Angiogram
# Fusion" (angiogram and rendering together, stereo pairs). Core in Core/.
vtk_module_add_module(AngioFusion::Rendering
  CLASSES vtkAFPerspectivePyramid vtkAFOverProjection vtkAFAngiogramFusion vtkAFRenderingPSF
  SOURCES vtkAFRenderingCamera.cxx vtkAFTransferTable.cxx
  PRIVATE_HEADERS vtkAFRenderingCamera.h vtkAFTransferTable.h)
vtk_module_link(AngioFusion::Rendering PRIVATE afRendering afResample afCommon)
