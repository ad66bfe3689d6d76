#include "vtkAFTrajectory.h"

#include "afFieldNames.h"
#include "afProjection.h"
#include "afTrajectory.h"
#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkLineSource.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>
#include <vtkTubeFilter.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkAFTrajectory);

namespace
{
std::string Lower(std::string s)
{
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

/// Entry and target from a point set: its "Entry" and "Target" labels, else its first two points.
std::string ReadEndPoints(vtkPointSet* set, af::Vec3& entry, af::Vec3& target)
{
  if (!set || set->GetNumberOfPoints() < 2)
  {
    return "the Points input needs an entry and a target point (labelled \"Entry\" and \"Target\", "
           "or the first two points)";
  }
  auto* labels = vtkStringArray::SafeDownCast(set->GetPointData()->GetAbstractArray("Label"));
  vtkIdType e = 0, t = 1;
  if (labels)
  {
    vtkIdType foundEntry = -1, foundTarget = -1;
    for (vtkIdType i = 0; i < labels->GetNumberOfValues(); ++i)
    {
      const std::string l = Lower(labels->GetValue(i));
      foundEntry = l == "entry" ? i : foundEntry;
      foundTarget = l == "target" ? i : foundTarget;
    }
    if (foundEntry >= 0 && foundTarget >= 0)
    {
      e = foundEntry;
      t = foundTarget;
    }
  }
  set->GetPoint(e, entry.data());
  set->GetPoint(t, target.data());
  return "";
}

/// Vessel segments from lines (with an optional "Radius" point array) or from the phantom's Truth
/// table ("VesselSegment" rows).
bool ReadVesselSegments(vtkDataObject* data, std::vector<af::VesselSegment>& vessels)
{
  if (auto* table = vtkTable::SafeDownCast(data))
  {
    auto* kind = vtkStringArray::SafeDownCast(table->GetColumnByName("Kind"));
    const char* names[8] = { "FrameX",    "FrameY",    "FrameZ", "FrameEndX",
                             "FrameEndY", "FrameEndZ", "Radius", "EndRadius" };
    vtkDataArray* c[8];
    for (int i = 0; i < 8; ++i)
    {
      c[i] = vtkArrayDownCast<vtkDataArray>(table->GetColumnByName(names[i]));
      if (!c[i])
      {
        return false;
      }
    }
    if (!kind)
    {
      return false;
    }
    for (vtkIdType r = 0; r < table->GetNumberOfRows(); ++r)
    {
      if (kind->GetValue(r) != "VesselSegment")
      {
        continue;
      }
      af::VesselSegment v;
      v.Start = af::Vec3(c[0]->GetTuple1(r), c[1]->GetTuple1(r), c[2]->GetTuple1(r));
      v.End = af::Vec3(c[3]->GetTuple1(r), c[4]->GetTuple1(r), c[5]->GetTuple1(r));
      v.StartRadius = c[6]->GetTuple1(r);
      v.EndRadius = c[7]->GetTuple1(r);
      vessels.push_back(v);
    }
    return true;
  }
  auto* poly = vtkPolyData::SafeDownCast(data);
  if (!poly || !poly->GetLines() || poly->GetLines()->GetNumberOfCells() == 0)
  {
    return false;
  }
  vtkDataArray* radius = poly->GetPointData()->GetArray("Radius");
  vtkCellArray* lines = poly->GetLines();
  lines->InitTraversal();
  vtkIdType count = 0;
  const vtkIdType* ids = nullptr;
  while (lines->GetNextCell(count, ids))
  {
    for (vtkIdType i = 0; i + 1 < count; ++i)
    {
      af::VesselSegment v;
      poly->GetPoint(ids[i], v.Start.data());
      poly->GetPoint(ids[i + 1], v.End.data());
      v.StartRadius = radius ? radius->GetTuple1(ids[i]) : 0.0;
      v.EndRadius = radius ? radius->GetTuple1(ids[i + 1]) : 0.0;
      vessels.push_back(v);
    }
  }
  return true;
}

vtkDoubleArray* Column(vtkTable* table, const char* name)
{
  vtkNew<vtkDoubleArray> column;
  column->SetName(name);
  table->AddColumn(column);
  return column;
}

/// The vessel volume's region (VesselRange of its one-component scalars) as a boundary surface in
/// frame mm: the iso-surface at 0.5 of its indicator, in index space, mapped by the grid. Empty
/// when no voxel lies in the range.
std::vector<af::Vec3> VesselSurface(vtkImageData* volume, vtkDataArray* scalars,
                                    const double range[2])
{
  const af::GridGeometry grid = afvtk::GridOfImage(volume);
  vtkNew<vtkImageData> indicator;
  indicator->SetDimensions(grid.Dimensions[0], grid.Dimensions[1], grid.Dimensions[2]);
  vtkNew<vtkFloatArray> inside;
  inside->SetNumberOfTuples(scalars->GetNumberOfTuples());
  vtkIdType count = 0;
  for (vtkIdType i = 0; i < scalars->GetNumberOfTuples(); ++i)
  {
    const double v = scalars->GetTuple1(i);
    const bool in = v >= range[0] && v <= range[1];
    inside->SetValue(i, in ? 1.0f : 0.0f);
    count += in ? 1 : 0;
  }
  indicator->GetPointData()->SetScalars(inside);
  std::vector<af::Vec3> surface;
  if (count > 0)
  {
    vtkNew<vtkFlyingEdges3D> contour;
    contour->SetInputData(indicator);
    contour->SetValue(0, 0.5);
    contour->ComputeNormalsOff();
    contour->ComputeGradientsOff();
    contour->ComputeScalarsOff();
    contour->Update();
    vtkPoints* points = contour->GetOutput()->GetPoints();
    for (vtkIdType i = 0; points && i < points->GetNumberOfPoints(); ++i)
    {
      af::Vec3 index;
      points->GetPoint(i, index.data());
      surface.push_back(grid.Origin + grid.Direction * grid.Spacing.cwiseProduct(index));
    }
  }
  return surface;
}

/// Whether `target` lies in the grid of `volume` (its cells, half a voxel beyond the centres).
bool InsideGrid(vtkImageData* volume, const af::Vec3& target)
{
  const af::GridGeometry grid = afvtk::GridOfImage(volume);
  const af::Mat3 A = grid.Spacing.cwiseInverse().asDiagonal() * grid.Direction.inverse();
  const af::Vec3 q = A * (target - grid.Origin);
  for (int a = 0; a < 3; ++a)
  {
    if (!(q(a) >= -0.5 && q(a) <= grid.Dimensions[a] - 0.5))
    {
      return false;
    }
  }
  return true;
}

/// Output 2: each camera's view name and the pixels of the entry, the target and the closest
/// approach (NaN without vessels); "" or what to fix in a camera.
std::string WriteProjections(vtkInformationVector* cameras, const af::Vec3& entry,
                             const af::Vec3& target, const af::TrajectoryPlan& plan,
                             vtkTable* projections)
{
  vtkNew<vtkStringArray> views;
  views->SetName("View");
  projections->AddColumn(views);
  const char* names[8] = { "Entry u",   "Entry v",   "Target u",    "Target v",
                           "On path u", "On path v", "On vessel u", "On vessel v" };
  vtkDoubleArray* columns[8];
  for (int i = 0; i < 8; ++i)
  {
    columns[i] = Column(projections, names[i]);
  }
  for (int c = 0; c < cameras->GetNumberOfInformationObjects(); ++c)
  {
    vtkDataObject* camera = vtkDataObject::GetData(cameras, c);
    af::Mat34 P;
    const std::string problem = afvtk::ReadProjectionMatrix(camera, P);
    if (!problem.empty())
    {
      projections->Initialize();
      return "camera " + std::to_string(c) + " " + problem;
    }
    std::string name = "Camera " + std::to_string(c);
    if (auto* n = vtkStringArray::SafeDownCast(
          camera->GetFieldData()->GetAbstractArray(af::field::ViewName)))
    {
      name = n->GetNumberOfValues() ? n->GetValue(0) : name;
    }
    views->InsertNextValue(name);
    const af::Vec3* X[4] = { &entry, &target, &plan.OnPath, &plan.OnVessel };
    for (int p = 0; p < 4; ++p)
    {
      const af::Vec2 uv =
        (p < 2 || plan.HasVessels) ? af::Project(P, *X[p]) : af::Vec2::Constant(std::nan(""));
      columns[2 * p]->InsertNextValue(uv(0));
      columns[2 * p + 1]->InsertNextValue(uv(1));
    }
  }
  return "";
}

/// Output 0: the probe's tube with the plan's values as field data.
void WriteTube(const af::Vec3& entry, const af::Vec3& target, const af::TrajectoryPlan& plan,
               double radius, int sides, vtkPolyData* tube)
{
  vtkNew<vtkLineSource> line;
  line->SetPoint1(entry.data());
  line->SetPoint2(target.data());
  vtkNew<vtkTubeFilter> tuber;
  tuber->SetInputConnection(line->GetOutputPort());
  tuber->SetRadius(radius);
  tuber->SetNumberOfSides(sides);
  tuber->CappingOn();
  tuber->Update();
  tube->ShallowCopy(tuber->GetOutput());
  vtkFieldData* fd = tube->GetFieldData();
  afvtk::AddValues(fd, "Length", &plan.Length, 1);
  afvtk::AddValues(fd, "ArcAngle", &plan.ArcDegrees, 1);
  afvtk::AddValues(fd, "RingAngle", &plan.RingDegrees, 1);
  afvtk::AddValues(fd, "Entry", entry.data(), 3);
  afvtk::AddValues(fd, "Target", target.data(), 3);
  if (plan.HasVessels)
  {
    afvtk::AddValues(fd, "Clearance", &plan.Clearance, 1);
    afvtk::AddValues(fd, "CentrelineDistance", &plan.CentrelineDistance, 1);
  }
}

/// Output 1: the closest approach, the two points and the line between them.
void WriteClosest(const af::TrajectoryPlan& plan, vtkPolyData* closest)
{
  vtkNew<vtkPoints> points;
  points->InsertNextPoint(plan.OnPath.data());
  points->InsertNextPoint(plan.OnVessel.data());
  vtkNew<vtkCellArray> verts, lines;
  const vtkIdType ids[2] = { 0, 1 };
  verts->InsertNextCell(1, &ids[0]);
  verts->InsertNextCell(1, &ids[1]);
  lines->InsertNextCell(2, ids);
  vtkNew<vtkStringArray> labels;
  labels->SetName("Label");
  labels->InsertNextValue("OnPath");
  labels->InsertNextValue("OnVessel");
  closest->SetPoints(points);
  closest->SetVerts(verts);
  closest->SetLines(lines);
  closest->GetPointData()->AddArray(labels);
}

/// Output 3: the summary, a measure and its value a row.
void WriteSummary(const af::TrajectoryPlan& plan, double radius, vtkTable* summary)
{
  vtkNew<vtkStringArray> measure;
  measure->SetName("Measure");
  vtkNew<vtkDoubleArray> value;
  value->SetName("Value");
  const auto row = [&](const std::string& name, double v)
  {
    measure->InsertNextValue(name);
    value->InsertNextValue(v);
  };
  row("Length (mm)", plan.Length);
  row("Arc angle (deg)", plan.ArcDegrees);
  row("Ring angle (deg)", plan.RingDegrees);
  const double none = std::nan("");
  row("Clearance, path axis to vessel wall (mm)", plan.HasVessels ? plan.Clearance : none);
  row("Clearance less the probe radius (mm)", plan.HasVessels ? plan.Clearance - radius : none);
  row("Path to the vessel's centreline (mm)", plan.HasVessels ? plan.CentrelineDistance : none);
  const char* axes[3] = { "X", "Y", "Z" };
  for (int a = 0; a < 3; ++a)
  {
    row(std::string("Closest on path ") + axes[a] + " (mm)",
        plan.HasVessels ? plan.OnPath(a) : none);
  }
  for (int a = 0; a < 3; ++a)
  {
    row(std::string("Closest on vessel ") + axes[a] + " (mm)",
        plan.HasVessels ? plan.OnVessel(a) : none);
  }
  summary->AddColumn(measure);
  summary->AddColumn(value);
}
} // namespace

vtkAFTrajectory::vtkAFTrajectory()
{
  this->SetNumberOfInputPorts(3);
  this->SetNumberOfOutputPorts(4);
}

void vtkAFTrajectory::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Entry: " << this->Entry[0] << " " << this->Entry[1] << " " << this->Entry[2]
     << "\n"
     << indent << "Target: " << this->Target[0] << " " << this->Target[1] << " " << this->Target[2]
     << "\n"
     << indent << "ProbeRadius: " << this->ProbeRadius << "\n"
     << indent << "ArcMounting: " << this->ArcMounting << "\n"
     << indent << "VesselRange: " << this->VesselRange[0] << " " << this->VesselRange[1] << "\n";
}

int vtkAFTrajectory::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkPointSet" : "vtkDataObject");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
  }
  return 1;
}

int vtkAFTrajectory::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port < 2 ? "vtkPolyData" : "vtkTable");
  return 1;
}

int vtkAFTrajectory::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                 vtkInformationVector* outputs)
{
  vtkPolyData* tube = vtkPolyData::GetData(outputs, 0);
  vtkPolyData* closest = vtkPolyData::GetData(outputs, 1);
  vtkTable* projections = vtkTable::GetData(outputs, 2);
  vtkTable* summary = vtkTable::GetData(outputs, 3);
  tube->Initialize();
  closest->Initialize();
  projections->Initialize();
  summary->Initialize();

  af::Vec3 entry(this->Entry), target(this->Target);
  if (inputs[0]->GetNumberOfInformationObjects())
  {
    const std::string problem = ReadEndPoints(vtkPointSet::GetData(inputs[0]), entry, target);
    if (!problem.empty())
    {
      vtkAFErrorMacro("Trajectory", problem);
      return 0;
    }
  }
  std::string problem = af::CheckTrajectory(entry, target);
  if (problem.empty() && !(this->ProbeRadius > 0 && std::isfinite(this->ProbeRadius)))
  {
    problem = "ProbeRadius must be a positive number of mm";
  }
  if (!problem.empty())
  {
    vtkAFErrorMacro("Trajectory", problem);
    return 0;
  }
  af::TrajectoryPlan plan =
    af::PlanTrajectory(entry, target, static_cast<af::ArcMounting>(this->ArcMounting));

  // The vessels: a vessel volume's boundary, or centrelines.
  vtkDataObject* vessels =
    inputs[1]->GetNumberOfInformationObjects() ? vtkDataObject::GetData(inputs[1]) : nullptr;
  if (auto* volume = vtkImageData::SafeDownCast(vessels))
  {
    vtkDataArray* scalars = this->GetInputArrayToProcess(0, volume);
    scalars = scalars ? scalars : volume->GetPointData()->GetScalars();
    if (!scalars || scalars->GetNumberOfComponents() != 1)
    {
      vtkErrorMacro("Trajectory: the vessel volume needs one-component point scalars (choose its "
                    "vessel or label array).");
      return 0;
    }
    if (!InsideGrid(volume, target))
    {
      vtkErrorMacro("Trajectory: the target lies outside the vessel volume; plan inside it or "
                    "connect the volume that holds the target.");
      return 0;
    }
    const std::vector<af::Vec3> surface = VesselSurface(volume, scalars, this->VesselRange);
    if (surface.empty())
    {
      vtkWarningMacro("Trajectory: no voxel of the vessel volume lies within VesselRange "
                      << this->VesselRange[0] << " .. " << this->VesselRange[1]
                      << "; no clearance.");
    }
    af::NearestSurfacePoint(entry, target, surface, plan);
  }
  else if (vessels)
  {
    std::vector<af::VesselSegment> segments;
    if (!ReadVesselSegments(vessels, segments))
    {
      vtkErrorMacro("Trajectory: the Vessels input is neither a vessel volume, nor centrelines (a "
                    "polydata of lines, optional \"Radius\" point array), nor the phantom's Truth "
                    "table.");
      return 0;
    }
    af::NearestVesselSegment(entry, target, segments, plan);
  }

  // The outputs: the projections, the tube, the closest approach and the summary.
  problem = WriteProjections(inputs[2], entry, target, plan, projections);
  if (!problem.empty())
  {
    vtkAFErrorMacro("Trajectory", problem);
    return 0;
  }
  WriteTube(entry, target, plan, this->ProbeRadius, this->TubeSides, tube);
  if (plan.HasVessels)
  {
    WriteClosest(plan, closest);
  }
  WriteSummary(plan, this->ProbeRadius, summary);
  return 1;
}
