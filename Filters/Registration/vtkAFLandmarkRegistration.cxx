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
  std::vector<std::string> labels, unmatched;
  std::vector<af::Vec3> m, f;
  for (const auto& [label, point] : moving)
  {
    const auto partner = fixed.find(label);
    if (partner == fixed.end())
    {
      unmatched.push_back(label);
      continue;
    }
    labels.push_back(label);
    m.push_back(point);
    f.push_back(partner->second);
  }
  for (const auto& entry : fixed)
  {
    if (!moving.count(entry.first))
    {
      unmatched.push_back(entry.first);
    }
  }
  if (!unmatched.empty())
  {
    std::ostringstream list;
    for (std::size_t i = 0; i < unmatched.size(); ++i)
    {
      list << (i ? ", " : "") << "'" << unmatched[i] << "'";
    }
    if (labels.empty())
    {
      vtkErrorMacro("Landmark Registration: no label is in both sets (mismatched labels: "
                    << list.str() << ").");
      return 0;
    }
    vtkWarningMacro("Landmark Registration: ignoring labels found in one set only: " << list.str());
  }

  af::LandmarkRegistration result;
  if (!af::RegisterLandmarks(m, f, static_cast<af::TransformModel>(this->Model), result, error))
  {
    vtkAFErrorMacro("Landmark Registration", error);
    return 0;
  }

  // One row per pair.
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
  for (std::size_t i = 0; i < labels.size(); ++i)
  {
    labelColumn->InsertNextValue(labels[i]);
    for (int c = 0; c < 3; ++c)
    {
      columns[c]->InsertNextValue(m[i][c]);
      columns[3 + c]->InsertNextValue(f[i][c]);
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
  static const char* const models[3] = { "Rigid", "Similarity", "Affine" };
  afvtk::AddString(fd, "Model", models[this->Model]);
  afvtk::AddString(fd, "Coplanar", result.Coplanar ? "yes" : "no");

  // Targets: mapped into the fixed space, with the error expected there.
  if (vtkPointSet* targets = vtkPointSet::GetData(inputs[2]))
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
      tre->InsertNextValue(af::PredictedTargetError(m, result.FleRms, target));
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
  return 1;
}

void vtkAFLandmarkRegistration::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Model: " << this->Model << "\n";
}
