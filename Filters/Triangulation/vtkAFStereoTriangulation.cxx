#include "vtkAFStereoTriangulation.h"

#include "afFieldNames.h"
#include "afTriangulation.h"
#include "vtkAFCommon.h"

#include <vtkDataArray.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <sstream>

vtkStandardNewMacro(vtkAFStereoTriangulation);

namespace
{
// One angiogram's camera and its labelled pixels.
struct ViewInput
{
  std::string Name;
  af::Mat34 P = af::Mat34::Zero();
  std::map<std::string, af::Vec2> Pixels;
  bool HadDepth = false; // some point had z != 0 (ignored)
};

// "" on success, else what is wrong with view `index` and what to do.
std::string ReadView(vtkPointSet* set, vtkDataObject* camera, int index, ViewInput& view)
{
  std::ostringstream where;
  where << "view " << index;
  if (!set)
  {
    return where.str() + " is not a point set; connect 2D points (u, v, 0) in pixels";
  }
  if (auto* name = vtkStringArray::SafeDownCast(set->GetFieldData()->GetAbstractArray(af::field::ViewName)))
  {
    if (name->GetNumberOfValues() > 0 && !name->GetValue(0).empty())
    {
      view.Name = name->GetValue(0);
      where << " (" << view.Name << ")";
    }
  }
  if (view.Name.empty())
  {
    view.Name = "View" + std::to_string(index);
  }

  // The camera: from the matching Cameras input, else the points' own field data.
  const std::string cameraProblem = afvtk::ReadProjectionMatrix(camera ? camera : set, view.P);
  if (!cameraProblem.empty())
  {
    return where.str() + (camera ? ": its camera " : " ") + cameraProblem;
  }

  // The labelled pixels.
  const vtkIdType count = set->GetNumberOfPoints();
  if (count == 0)
  {
    return "";
  }
  auto* labels = vtkStringArray::SafeDownCast(set->GetPointData()->GetAbstractArray("Label"));
  if (!labels || labels->GetNumberOfValues() != count)
  {
    return where.str() +
      " has no \"Label\" string point array; label each point so the views "
      "can be matched";
  }
  for (vtkIdType i = 0; i < count; ++i)
  {
    double p[3];
    set->GetPoint(i, p);
    if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
    {
      return where.str() + " has a non-finite pixel at label '" + labels->GetValue(i) +
        "'; remove that point";
    }
    view.HadDepth = view.HadDepth || p[2] != 0.0;
    if (!view.Pixels.emplace(labels->GetValue(i), af::Vec2(p[0], p[1])).second)
    {
      return where.str() + " uses the label '" + labels->GetValue(i) + "' twice";
    }
  }
  return "";
}

std::string QuotedList(const std::vector<std::string>& names)
{
  std::ostringstream list;
  const std::size_t shown = std::min<std::size_t>(names.size(), 20);
  for (std::size_t i = 0; i < shown; ++i)
  {
    list << (i ? ", " : "") << "'" << names[i] << "'";
  }
  if (names.size() > shown)
  {
    list << " and " << names.size() - shown << " more";
  }
  return list.str();
}

vtkSmartPointer<vtkDoubleArray> NewArray(const char* name, int components)
{
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(name);
  array->SetNumberOfComponents(components);
  return array;
}

/// Each label's pixel in every view that sees it.
using Matches = std::map<std::string, std::vector<std::optional<af::Vec2>>>;

/// The labels seen in two views or more; `single` those seen in one only.
Matches MatchLabels(const std::vector<ViewInput>& views, std::vector<std::string>& single)
{
  const int viewCount = static_cast<int>(views.size());
  Matches matched;
  for (int v = 0; v < viewCount; ++v)
  {
    for (const auto& [label, pixel] : views[v].Pixels)
    {
      auto& entry = matched[label];
      entry.resize(viewCount);
      entry[v] = pixel;
    }
  }
  for (auto it = matched.begin(); it != matched.end();)
  {
    const auto seen = std::count_if(it->second.begin(), it->second.end(),
                                    [](const std::optional<af::Vec2>& p) { return p.has_value(); });
    if (seen < 2)
    {
      single.push_back(it->first);
      it = matched.erase(it);
    }
    else
    {
      ++it;
    }
  }
  return matched;
}

/// The triangulated points and their measures, one entry per label triangulated.
struct TriangulatedPoints
{
  vtkNew<vtkPoints> Points;
  vtkNew<vtkStringArray> Labels;
  vtkSmartPointer<vtkDoubleArray> Rms, Residuals, Depth, Lateral, Angle, Covariance;
  vtkNew<vtkIntArray> SeenBy;
  std::vector<std::string> Failed; ///< "'label': why" of each label that could not be

  explicit TriangulatedPoints(const std::vector<ViewInput>& views)
  {
    this->Points->SetDataTypeToDouble();
    this->Labels->SetName("Label");
    this->Rms = NewArray("ReprojectionRMS", 1);
    this->Residuals = NewArray("Residuals", static_cast<int>(views.size()));
    for (std::size_t v = 0; v < views.size(); ++v)
    {
      this->Residuals->SetComponentName(static_cast<vtkIdType>(v), views[v].Name.c_str());
    }
    this->Depth = NewArray("DepthUncertainty", 1);
    this->Lateral = NewArray("LateralUncertainty", 1);
    this->Angle = NewArray("StereoAngle", 1);
    this->Covariance = NewArray("Covariance", 9);
    this->SeenBy->SetName("ViewCount");
  }
};

/// Triangulate every matched label through the views' cameras.
void TriangulateLabels(const std::vector<ViewInput>& views, const Matches& matched,
                       af::TriangulationParams params, TriangulatedPoints& out)
{
  std::vector<af::Mat34> cameras;
  for (const ViewInput& view : views)
  {
    cameras.push_back(view.P);
    params.CameraNames.push_back(view.Name);
  }
  for (const auto& [label, pixels] : matched)
  {
    af::Triangulation result;
    std::string error;
    if (!af::TriangulatePoint(cameras, pixels, params, result, error))
    {
      out.Failed.push_back("'" + label + "': " + error);
      continue;
    }
    out.Points->InsertNextPoint(result.Position.data());
    out.Labels->InsertNextValue(label);
    out.Rms->InsertNextValue(result.ReprojectionRms);
    out.Residuals->InsertNextTuple(result.Residuals.data());
    out.Depth->InsertNextValue(result.DepthUncertainty);
    out.Lateral->InsertNextValue(result.LateralUncertainty);
    out.Angle->InsertNextValue(result.StereoAngle);
    const Eigen::Matrix<double, 3, 3, Eigen::RowMajor> c = result.Covariance;
    out.Covariance->InsertNextTuple(c.data());
    out.SeenBy->InsertNextValue(result.ViewCount);
  }
}

/// Output 0: the points as vertices with their measures; output 1: the same a row each, with X,
/// Y, Z; both with the pixel noise and the views' names as field data.
void WriteOutputs(const TriangulatedPoints& t, const std::vector<ViewInput>& views,
                  double pixelNoise, vtkPolyData* output, vtkTable* table)
{
  const vtkIdType n = t.Points->GetNumberOfPoints();
  output->SetPoints(t.Points);
  output->AllocateEstimate(n, 1);
  for (vtkIdType i = 0; i < n; ++i)
  {
    output->InsertNextCell(VTK_VERTEX, 1, &i);
  }
  vtkPointData* pd = output->GetPointData();
  pd->AddArray(t.Labels);
  for (vtkDataArray* array : std::initializer_list<vtkDataArray*>{
         t.Rms, t.Residuals, t.Depth, t.Lateral, t.Angle, t.Covariance, t.SeenBy })
  {
    pd->AddArray(array);
  }
  table->AddColumn(t.Labels);
  const char* axes[3] = { "X", "Y", "Z" };
  for (int a = 0; a < 3; ++a)
  {
    auto column = NewArray(axes[a], 1);
    for (vtkIdType i = 0; i < n; ++i)
    {
      column->InsertNextValue(t.Points->GetPoint(i)[a]);
    }
    table->AddColumn(column);
  }
  for (int a = 1; a < pd->GetNumberOfArrays(); ++a)
  {
    table->AddColumn(pd->GetAbstractArray(a));
  }
  vtkNew<vtkStringArray> viewNames;
  viewNames->SetName("ViewNames");
  for (const ViewInput& view : views)
  {
    viewNames->InsertNextValue(view.Name);
  }
  for (vtkFieldData* fd : { output->GetFieldData(), table->GetFieldData() })
  {
    afvtk::AddValues(fd, "PixelNoise", &pixelNoise, 1);
    fd->AddArray(viewNames);
  }
}
/// Every view's points and camera, read once (ReadView); the views whose points had a depth
/// (ignored) and the points in all; "" or what to fix.
std::string ReadViews(vtkInformationVector** inputs, std::vector<ViewInput>& views,
                      std::vector<std::string>& depthIgnored, vtkIdType& pointCount)
{
  const int viewCount = inputs[0]->GetNumberOfInformationObjects();
  if (viewCount < 2)
  {
    return std::to_string(viewCount) +
      " view(s) connected; connect the labelled points of two or more angiograms (a stereo pair) "
      "to the input";
  }
  const int cameraCount = inputs[1]->GetNumberOfInformationObjects();
  if (cameraCount != 0 && cameraCount != viewCount)
  {
    return std::to_string(cameraCount) + " camera(s) for " + std::to_string(viewCount) +
      " views; connect one Angiogram Camera per view, in the order of the views, or none";
  }
  views.assign(viewCount, ViewInput());
  for (int v = 0; v < viewCount; ++v)
  {
    vtkPointSet* set = vtkPointSet::GetData(inputs[0], v);
    vtkDataObject* camera = cameraCount ? vtkDataObject::GetData(inputs[1], v) : nullptr;
    const std::string error = ReadView(set, camera, v, views[v]);
    if (!error.empty())
    {
      return error;
    }
    pointCount += set->GetNumberOfPoints();
    if (views[v].HadDepth)
    {
      depthIgnored.push_back(views[v].Name);
    }
  }
  return "";
}
} // namespace

std::string vtkAFStereoTriangulation::CheckProperties() const
{
  std::ostringstream problem;
  if (!(this->PixelNoise > 0.0) || !std::isfinite(this->PixelNoise))
  {
    problem << "PixelNoise must be positive and finite (got " << this->PixelNoise
            << " px); 0.3 px suits picked pellet centres";
  }
  else if (!(this->MinimumStereoAngle >= 0.0) || !(this->MinimumStereoAngle < 90.0))
  {
    problem << "MinimumStereoAngle must lie in [0, 90) degrees (got " << this->MinimumStereoAngle
            << ")";
  }
  return problem.str();
}

vtkAFStereoTriangulation::vtkAFStereoTriangulation()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(2);
  this->SetNumberOfOutputPorts(2);
}

int vtkAFStereoTriangulation::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), port == 0 ? "vtkPointSet" : "vtkDataObject");
  info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
  // Optional for the executive only, so that zero views reach RequestData and get a message that
  // says what to connect.
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkAFStereoTriangulation::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkPolyData" : "vtkTable");
  return 1;
}

int vtkAFStereoTriangulation::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                          vtkInformationVector* outputs)
{
  vtkPolyData* output = vtkPolyData::GetData(outputs, 0);
  vtkTable* table = vtkTable::GetData(outputs, 1);
  output->Initialize();
  table->Initialize();

  // Check the properties and read every view once.
  std::vector<ViewInput> views;
  std::vector<std::string> depthIgnored;
  vtkIdType pointCount = 0;
  std::string problem = this->CheckProperties();
  if (problem.empty())
  {
    problem = ReadViews(inputs, views, depthIgnored, pointCount);
  }
  if (!problem.empty())
  {
    vtkAFErrorMacro("Stereo Triangulation", problem);
    return 0;
  }
  if (pointCount == 0)
  {
    return 1;
  }
  if (!depthIgnored.empty())
  {
    vtkWarningMacro("Stereo Triangulation: ignoring the z coordinate of the points of "
                    << QuotedList(depthIgnored) << "; points are pixels (u, v, 0).");
  }

  // Match the views by label, triangulate each label seen twice or more, write the outputs.
  std::vector<std::string> single;
  const Matches matched = MatchLabels(views, single);
  if (matched.empty())
  {
    vtkErrorMacro("Stereo Triangulation: no label is seen in two views (mismatched labels: "
                  << QuotedList(single) << "); label the same point alike in every view.");
    return 0;
  }
  if (!single.empty())
  {
    vtkWarningMacro(
      "Stereo Triangulation: leaving out labels seen in one view only: " << QuotedList(single));
  }
  af::TriangulationParams params;
  params.PixelNoise = this->PixelNoise;
  params.MinimumStereoAngle = this->MinimumStereoAngle;
  TriangulatedPoints triangulated(views);
  TriangulateLabels(views, matched, params, triangulated);
  if (!triangulated.Failed.empty())
  {
    std::ostringstream list;
    for (const std::string& f : triangulated.Failed)
    {
      list << "\n  " << f;
    }
    if (triangulated.Points->GetNumberOfPoints() == 0)
    {
      vtkErrorMacro("Stereo Triangulation: no label could be triangulated:" << list.str());
      return 0;
    }
    vtkWarningMacro("Stereo Triangulation: leaving out " << triangulated.Failed.size()
                                                         << " label(s):" << list.str());
  }
  WriteOutputs(triangulated, views, this->PixelNoise, output, table);
  return 1;
}

void vtkAFStereoTriangulation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "PixelNoise: " << this->PixelNoise << " px\n";
  os << indent << "MinimumStereoAngle: " << this->MinimumStereoAngle << " degrees\n";
}
