#include "vtkAFStereoCursor.h"

#include "afFieldNames.h"
#include "afProjection.h"
#include "vtkAFCommon.h"

#include <vtkCellArray.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <cmath>
#include <string>

vtkStandardNewMacro(vtkAFStereoCursor);

vtkAFStereoCursor::vtkAFStereoCursor()
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(2);
}

void vtkAFStereoCursor::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Position: " << this->Position[0] << " " << this->Position[1] << " "
     << this->Position[2] << "\n"
     << indent << "Size: " << this->Size << "\n";
}

int vtkAFStereoCursor::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataObject");
  info->Set(vtkAlgorithm::INPUT_IS_REPEATABLE(), 1);
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1); // refused with a message in RequestData
  return 1;
}

int vtkAFStereoCursor::FillOutputPortInformation(int port, vtkInformation* info)
{
  info->Set(vtkDataObject::DATA_TYPE_NAME(), port == 0 ? "vtkPolyData" : "vtkTable");
  return 1;
}

int vtkAFStereoCursor::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                   vtkInformationVector* outputs)
{
  vtkPolyData* cursor = vtkPolyData::GetData(outputs, 0);
  vtkTable* table = vtkTable::GetData(outputs, 1);
  cursor->Initialize();
  table->Initialize();
  const af::Vec3 X(this->Position);
  if (!X.allFinite() || !(this->Size > 0) || !std::isfinite(this->Size))
  {
    vtkErrorMacro("Stereo Cursor: the position must be finite and the size positive.");
    return 0;
  }
  const int cameras = inputs[0]->GetNumberOfInformationObjects();
  if (cameras == 0)
  {
    vtkErrorMacro("Stereo Cursor: no camera is connected; connect the Angiogram Camera of every view "
                  "the cursor should appear in.");
    return 0;
  }
  vtkNew<vtkStringArray> views;
  views->SetName("View");
  vtkNew<vtkDoubleArray> us, vs, depths;
  us->SetName("u");
  vs->SetName("v");
  depths->SetName("Depth");
  for (int c = 0; c < cameras; ++c)
  {
    vtkDataObject* camera = vtkDataObject::GetData(inputs[0], c);
    af::Mat34 P;
    const std::string problem = afvtk::ReadProjectionMatrix(camera, P);
    if (!problem.empty())
    {
      vtkErrorMacro("Stereo Cursor: camera " << c << " " << problem << ".");
      return 0;
    }
    af::Mat34 normalised = P;
    af::NormalizeProjection(normalised);
    const double depth = af::ProjectiveDepth(normalised, X);
    if (!(depth > 0))
    {
      vtkErrorMacro("Stereo Cursor: the position lies behind the X-ray source of camera " << c
                                                                                    << "; move it into the head.");
      return 0;
    }
    std::string name = "Camera " + std::to_string(c);
    if (auto* n = vtkStringArray::SafeDownCast(camera->GetFieldData()->GetAbstractArray(af::field::ViewName)))
    {
      name = n->GetNumberOfValues() ? n->GetValue(0) : name;
    }
    const af::Vec2 uv = af::Project(P, X);
    views->InsertNextValue(name);
    us->InsertNextValue(uv(0));
    vs->InsertNextValue(uv(1));
    depths->InsertNextValue(depth);
  }
  table->AddColumn(views);
  table->AddColumn(us);
  table->AddColumn(vs);
  table->AddColumn(depths);

  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines, verts;
  points->InsertNextPoint(X.data());
  const vtkIdType centre = 0;
  verts->InsertNextCell(1, &centre);
  for (int a = 0; a < 3; ++a)
  {
    af::Vec3 d = af::Vec3::Zero();
    d(a) = 0.5 * this->Size;
    const af::Vec3 p = X - d, q = X + d;
    const vtkIdType ids[2] = { points->InsertNextPoint(p.data()), points->InsertNextPoint(q.data()) };
    lines->InsertNextCell(2, ids);
  }
  cursor->SetPoints(points);
  cursor->SetVerts(verts);
  cursor->SetLines(lines);
  return 1;
}
