# AngioFusion::Common: VTK-side helpers every AngioFusion module uses (threading backend, progress
# over parallel chunks, field-data conventions, volume inputs and their grids, the pipeline's
# information keys, the pyramid record). The VTK-free core of the same name is in Core/.
vtk_module_add_module(AngioFusion::Common
  CLASSES vtkAFAlgorithm
  SOURCES vtkAFCommon.cxx vtkAFImageInput.cxx vtkAFPieces.cxx vtkAFPipelineKeys.cxx vtkAFPyramidRecord.cxx
  HEADERS vtkAFCommon.h vtkAFImageInput.h vtkAFPieces.h vtkAFPipelineKeys.h vtkAFPyramidRecord.h)
vtk_module_link(AngioFusion::Common PUBLIC afCommon)
