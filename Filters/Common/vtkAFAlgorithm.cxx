#include "vtkAFAlgorithm.h"

#include "vtkAFPieces.h"

#include <vtkDemandDrivenPipeline.h>
#include <vtkInformation.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkTypeBool vtkAFAlgorithm::ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                                           vtkInformationVector* outputs)
{
  return afvtk::ProcessRequest(this, request, inputs, outputs,
                               [&] { return this->Dispatch(request, inputs, outputs); });
}

int vtkAFAlgorithm::Dispatch(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    return this->RequestInformation(request, inputs, outputs);
  }
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
  {
    return this->RequestUpdateExtent(request, inputs, outputs);
  }
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA()))
  {
    return this->RequestData(request, inputs, outputs);
  }
  return this->Superclass::ProcessRequest(request, inputs, outputs);
}
