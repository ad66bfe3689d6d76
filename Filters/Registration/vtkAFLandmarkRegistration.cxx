#include "vtkAFLandmarkRegistration.h"

#include "afLandmarkRegistration.h"
#include "vtkAFCommon.h"

#include <vtkAbstractArray.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <map>
#include <sstream>

vtkStandardNewMacro(vtkAFLandmarkRegistration);


vtkAFLandmarkRegistration::vtkAFLandmarkRegistration()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(3);
  this->SetNumberOfOutputPorts(2);
}

int vtkAFLandmarkRegistration::FillInputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  if (port == 2)
  {
    info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  }
  return 1;
}

int vtkAFLandmarkRegistration::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkTable" : "vtkPolyData");
  return 1;
}

namespace
{
/// The landmarks of both sets that share a label, in label order, and the labels in one set only.
struct LabelPairs
{
  std::vector<std::string> Labels, Unmatched;
  std::vector<af::Vec3> Moving, Fixed;
};

LabelPairs PairByLabel(const std::map<std::string, af::Vec3>& moving,
                       const std::map<std::string, af::Vec3>& fixed)
{
  LabelPairs pairs;
  for (const auto& [label, point] : moving)
  {
    const auto partner = fixed.find(label);
    if (partner == fixed.end())
    {
      pairs.Unmatched.push_back(label);
      continue;
    }
    pairs.Labels.push_back(label);
    pairs.Moving.push_back(point);
    pairs.Fixed.push_back(partner->second);
  }
  for (const auto& entry : fixed)
  {
    if (!moving.count(entry.first))
    {
      pairs.Unmatched.push_back(entry.first);
    }
  }
  return pairs;
}

/// One row per pair (label, both points, residual), and the fit in the table's field data.
void WritePairTable(const LabelPairs& pairs, const af::LandmarkRegistration& result,
                    const char* model, vtkTable* table)
{
  vtkNew<vtkStringArray> labelColumn;
  labelColumn->SetName("Label");
  const char* names[7] = {
    "MovingX", "MovingY", "MovingZ", "FixedX", "FixedY", "FixedZ", "Residual"
  };
  std::vector<vtkSmartPointer<vtkDoubleArray>> columns;
  for (const char* name : names)
  {
    columns.push_back(vtkSmartPointer<vtkDoubleArray>::New());
    columns.back()->SetName(name);
  }
  for (std::size_t i = 0; i < pairs.Labels.size(); ++i)
  {
    labelColumn->InsertNextValue(pairs.Labels[i]);
    for (int c = 0; c < 3; ++c)
    {
      columns[c]->InsertNextValue(pairs.Moving[i][c]);
      columns[3 + c]->InsertNextValue(pairs.Fixed[i][c]);
    }
    columns[6]->InsertNextValue(result.Residuals[i]);
  }
  table->AddColumn(labelColumn);
  for (auto& column : columns)
  {
    table->AddColumn(column);
  }
  vtkFieldData* fd = table->GetFieldData();
  afvtk::AddMatrix(fd, "FixedFromMoving", result.FixedFromMoving);
  afvtk::AddValues(fd, "FRE", &result.FreRms, 1);
  afvtk::AddValues(fd, "FLE", &result.FleRms, 1);
  afvtk::AddValues(fd, "Scale", &result.Scale, 1);
  afvtk::AddString(fd, "Model", model);
  afvtk::AddString(fd, "Coplanar", result.Coplanar ? "yes" : "no");
}

/// The targets mapped into the fixed space, with the error expected there (PredictedTRE).
void WriteTargets(vtkPointSet* targets, const std::vector<af::Vec3>& moving,
                  const af::LandmarkRegistration& result, vtkPolyData* targetsOut)
{
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> tre;
  tre->SetName("PredictedTRE");
  for (vtkIdType i = 0; i < targets->GetNumberOfPoints(); ++i)
  {
    double p[3];
    targets->GetPoint(i, p);
    const af::Vec3 target(p);
    points->InsertNextPoint(af::TransformPoint(result.FixedFromMoving, target).data());
    tre->InsertNextValue(af::PredictedTargetError(moving, result.FleRms, target));
  }
  targetsOut->SetPoints(points);
  targetsOut->GetPointData()->PassData(targets->GetPointData());
  targetsOut->GetPointData()->AddArray(tre);
  targetsOut->AllocateEstimate(targets->GetNumberOfPoints(), 1);
  for (vtkIdType i = 0; i < targets->GetNumberOfPoints(); ++i)
  {
    targetsOut->InsertNextCell(VTK_VERTEX, 1, &i);
  }
}
} // namespace

int vtkAFLandmarkRegistration::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                           vtkInformationVector* outputs)
{
  vtkTable* table = vtkTable::GetData(outputs, 0);
  vtkPolyData* targetsOut = vtkPolyData::GetData(outputs, 1);
  table->Initialize();
  targetsOut->Initialize();
  if (this->Model < RIGID || this->Model > AFFINE)
  {
    vtkErrorMacro("Model must be 0 (rigid), 1 (similarity) or 2 (affine), got " << this->Model);
    return 0;
  }

  // Pair the two sets by label.
  std::map<std::string, af::Vec3> moving, fixed;
  std::string error = afvtk::ReadLabelledPoints(vtkPointSet::GetData(inputs[0]), "moving", moving);
  if (error.empty())
  {
    error = afvtk::ReadLabelledPoints(vtkPointSet::GetData(inputs[1]), "fixed", fixed);
  }
  if (!error.empty())
  {
    vtkAFErrorMacro("Landmark Registration", error);
    return 0;
  }
  const LabelPairs pairs = PairByLabel(moving, fixed);
  if (!pairs.Unmatched.empty())
  {
    std::ostringstream list;
    for (std::size_t i = 0; i < pairs.Unmatched.size(); ++i)
    {
      list << (i ? ", " : "") << "'" << pairs.Unmatched[i] << "'";
    }
    if (pairs.Labels.empty())
    {
      vtkErrorMacro("Landmark Registration: no label is in both sets (mismatched labels: "
                    << list.str() << ").");
      return 0;
    }
    vtkWarningMacro("Landmark Registration: ignoring labels found in one set only: " << list.str());
  }

  // Fit, then write the pairs and the targets.
  af::LandmarkRegistration result;
  if (!af::RegisterLandmarks(pairs.Moving, pairs.Fixed,
                             static_cast<af::TransformModel>(this->Model), result, error))
  {
    vtkAFErrorMacro("Landmark Registration", error);
    return 0;
  }
  static const char* const models[3] = { "Rigid", "Similarity", "Affine" };
  WritePairTable(pairs, result, models[this->Model], table);
  if (vtkPointSet* targets = vtkPointSet::GetData(inputs[2]))
  {
    WriteTargets(targets, pairs.Moving, result, targetsOut);
  }
  return 1;
}

void vtkAFLandmarkRegistration::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Model: " << this->Model << "\n";
}
