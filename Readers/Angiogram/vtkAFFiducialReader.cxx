#include "vtkAFFiducialReader.h"

#include "afFiducialFile.h"
#include "vtkAFCommon.h"
#include "vtkAFPieces.h"

#include <vtkCellArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <vtksys/SystemTools.hxx>

vtkStandardNewMacro(vtkAFFiducialReader);

vtkAFProcessRequestMacro(vtkAFFiducialReader);

vtkAFFiducialReader::vtkAFFiducialReader()
{
  this->SetNumberOfInputPorts(0);
}

int vtkAFFiducialReader::CanReadFile(const char* name)
{
  return name && vtksys::SystemTools::FileExists(name, true) &&
      af::FiducialFormatFromName(name) != af::FiducialFormat::Unknown
    ? 1
    : 0;
}

int vtkAFFiducialReader::RequestData(vtkInformation*, vtkInformationVector**,
                                     vtkInformationVector* outputs)
{
  vtkPolyData* output = vtkPolyData::GetData(outputs, 0);
  const auto fail = [&](const std::string& message)
  {
    vtkErrorMacro("Fiducial Reader: " << message);
    if (output)
    {
      output->Initialize();
    }
    return 0;
  };
  if (!output)
  {
    return fail("no output data object");
  }
  if (this->FileName.empty())
  {
    return fail("no FileName; choose a .csv, .fcsv or .mrk.json file");
  }
  if (vtksys::SystemTools::FileIsDirectory(this->FileName))
  {
    return fail("'" + this->FileName +
                "' is a folder; choose a .csv, .fcsv or .mrk.json file inside it");
  }
  if (!vtksys::SystemTools::FileExists(this->FileName, true))
  {
    return fail("'" + this->FileName + "' does not exist");
  }

  af::FiducialSet set = af::ReadFiducialFile(this->FileName);
  if (!set.Ok)
  {
    return fail(set.Error);
  }
  for (const std::string& w : set.Warnings)
  {
    vtkWarningMacro("Fiducial Reader: " << w);
  }
  if (this->ConvertToLPS)
  {
    af::ConvertFiducialsToLps(set);
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> vertices;
  vtkNew<vtkStringArray> labels;
  labels->SetName("Label");
  for (const af::Fiducial& p : set.Points)
  {
    const vtkIdType id = points->InsertNextPoint(p.Position.data());
    vertices->InsertNextCell(1, &id);
    labels->InsertNextValue(p.Label);
  }
  output->Initialize();
  output->SetPoints(points);
  output->SetVerts(vertices);
  output->GetPointData()->AddArray(labels);
  vtkFieldData* fd = output->GetFieldData();
  afvtk::AddString(fd, "CoordinateSystem", af::FiducialCoordinatesName(set.Coordinates));
  afvtk::AddString(fd, "StoredCoordinateSystem", af::FiducialCoordinatesName(set.Stored));
  afvtk::AddString(fd, "FiducialFormat", set.Format);
  return 1;
}

void vtkAFFiducialReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
  os << indent << "ConvertToLPS: " << this->ConvertToLPS << "\n";
}

