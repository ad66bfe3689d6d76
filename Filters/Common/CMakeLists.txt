# AngioFusion::Common: VTK-side helpers every AngioFusion module uses (threading backend, progress
# over parallel chunks, field-data conventions). The VTK-free core of the same name is in Core/.
vtk_module_add_module(AngioFusion::Common
  SOURCES vtkAFCommon.cxx
  HEADERS vtkAFCommon.h)
vtk_module_link(AngioFusion::Common PUBLIC afCommon)
