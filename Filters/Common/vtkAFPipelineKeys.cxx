#include "vtkAFPipelineKeys.h"

#include <vtkAlgorithm.h>
#include <vtkDataObject.h>
#include <vtkExecutive.h>
#include <vtkInformation.h>
#include <vtkInformationDoubleVectorKey.h>
#include <vtkInformationExecutivePortKey.h>
#include <vtkInformationIntegerKey.h>
#include <vtkInformationStringKey.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <vector>

namespace
{
/// An integer key that filters downstream inherit in REQUEST_INFORMATION, as VTK's meta-data
/// keys do: an image derived from one whose geometry comes with its data (a programmable filter
/// on a localised volume) has its geometry from data too, until a filter announces its own.
class GeometryFromDataKey : public vtkInformationIntegerKey
{
public:
  GeometryFromDataKey(const char* name, const char* location)
    : vtkInformationIntegerKey(name, location)
  {
  }
  void CopyDefaultInformation(vtkInformation* request, vtkInformation* from,
                              vtkInformation* to) override
  {
    if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_INFORMATION()))
    {
      this->ShallowCopy(from, to);
    }
  }
};

auto* const ProjectionMatrixKey =
  new vtkInformationDoubleVectorKey("PROJECTION_MATRIX", "vtkAFPipelineKeys", 12);
auto* const FrameModelKey = new vtkInformationStringKey("FRAME_MODEL", "vtkAFPipelineKeys");
auto* const GeometryFromData = new GeometryFromDataKey("GEOMETRY_FROM_DATA", "vtkAFPipelineKeys");
auto* const WholeOnFirstPiece =
  new vtkInformationIntegerKey("WHOLE_ON_FIRST_PIECE", "vtkAFPipelineKeys");
} // namespace

vtkInformationDoubleVectorKey* vtkAFPipelineKeys::PROJECTION_MATRIX()
{
  return ProjectionMatrixKey;
}

vtkInformationStringKey* vtkAFPipelineKeys::FRAME_MODEL()
{
  return FrameModelKey;
}

vtkInformationIntegerKey* vtkAFPipelineKeys::GEOMETRY_FROM_DATA()
{
  return GeometryFromData;
}

vtkInformationIntegerKey* vtkAFPipelineKeys::WHOLE_ON_FIRST_PIECE()
{
  return WholeOnFirstPiece;
}

namespace
{
vtkAlgorithm* ProducerOf(vtkInformation* info)
{
  vtkExecutive* executive = vtkExecutive::PRODUCER()->GetExecutive(info);
  return executive ? executive->GetAlgorithm() : nullptr;
}

/// `info`, then, past each vtkPVPostFilter ParaView puts after a source, that filter's input's.
std::vector<vtkInformation*> PastPostFilters(vtkInformation* info)
{
  std::vector<vtkInformation*> chain;
  for (vtkInformation* at = info; at && chain.size() < 4;)
  {
    chain.push_back(at);
    vtkAlgorithm* producer = ProducerOf(at);
    if (!producer || !producer->IsA("vtkPVPostFilter") ||
        producer->GetNumberOfInputConnections(0) < 1)
    {
      break;
    }
    at = producer->GetInputInformation(0, 0);
  }
  return chain;
}
} // namespace

vtkInformation* vtkAFPipelineKeys::Announcing(vtkInformation* info, vtkInformationKey* key)
{
  for (vtkInformation* at : PastPostFilters(info))
  {
    if (at->Has(key))
    {
      return at;
    }
  }
  return info;
}

vtkDataObject* vtkAFPipelineKeys::HeldData(vtkInformation* info)
{
  for (vtkInformation* at : PastPostFilters(info))
  {
    vtkAlgorithm* producer = ProducerOf(at);
    if (producer && producer->IsA("vtkTrivialProducer"))
    {
      return at->Get(vtkDataObject::DATA_OBJECT());
    }
  }
  return nullptr;
}

void vtkAFPipelineKeys::AnnounceProjection(vtkInformation* info, const af::Mat34& P)
{
  double values[12];
  for (int i = 0; i < 12; ++i)
  {
    values[i] = P(i / 4, i % 4);
  }
  info->Set(PROJECTION_MATRIX(), values, 12);
}

bool vtkAFPipelineKeys::AnnouncedProjection(vtkInformation* info, af::Mat34& P)
{
  info = Announcing(info, PROJECTION_MATRIX());
  if (!info || !info->Has(PROJECTION_MATRIX()) || info->Length(PROJECTION_MATRIX()) != 12)
  {
    return false;
  }
  const double* values = info->Get(PROJECTION_MATRIX());
  for (int i = 0; i < 12; ++i)
  {
    P(i / 4, i % 4) = values[i];
  }
  af::Mat34 check = P; // checked only: a mirrored image's P keeps its sign
  return af::NormalizeProjection(check);
}
