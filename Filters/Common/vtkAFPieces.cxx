#include "vtkAFPieces.h"

#include "vtkAFCommon.h"
#include "vtkAFPipelineKeys.h"

#include <vtkAlgorithm.h>
#include <vtkAlgorithmOutput.h>
#include <vtkDataObject.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkExecutive.h>
#include <vtkExtentTranslator.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationIntegerKey.h>
#include <vtkInformationVector.h>
#include <vtkMultiProcessController.h>
#include <vtkNew.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <algorithm>

namespace afvtk
{
namespace
{
using SDDP = vtkStreamingDemandDrivenPipeline;

/// Ask every connection of every input port for what piece `piece` of `pieces` needs: all of its
/// data for the first piece, nothing (an empty extent) for the others. An AngioFusion producer
/// is asked for the same number of pieces as we are, so that a producer asked by us and by a view
/// alike computes once (the executive executes an output again for another number of pieces);
/// any other producer for the first of one piece, or it would give only its part.
void RequestInputs(vtkAlgorithm* algorithm, vtkInformationVector** inputs, int piece, int pieces)
{
  static const int nothing[6] = { 0, -1, 0, -1, 0, -1 };
  for (int port = 0; port < algorithm->GetNumberOfInputPorts(); ++port)
  {
    for (int c = 0; c < inputs[port]->GetNumberOfInformationObjects(); ++c)
    {
      vtkInformation* in = inputs[port]->GetInformationObject(c);
      const bool ours = vtkAFPipelineKeys::Announcing(in, vtkAFPipelineKeys::WHOLE_ON_FIRST_PIECE())
                          ->Has(vtkAFPipelineKeys::WHOLE_ON_FIRST_PIECE());
      in->Set(SDDP::UPDATE_PIECE_NUMBER(), piece);
      in->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), ours || piece != 0 ? pieces : 1);
      in->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
      if (in->Has(SDDP::WHOLE_EXTENT()))
      {
        in->Set(SDDP::UPDATE_EXTENT(), piece == 0 ? in->Get(SDDP::WHOLE_EXTENT()) : nothing, 6);
      }
    }
  }
}
} // namespace

bool OnFirstRank()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  return !controller || controller->GetLocalProcessId() == 0;
}

void UpdateAsFirstPiece(vtkAlgorithmOutput* connection)
{
  vtkAlgorithm* producer = connection->GetProducer();
  const int port = connection->GetIndex();
  producer->UpdateInformation();
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int pieces = controller ? std::max(1, controller->GetNumberOfProcesses()) : 1;
  vtkInformation* out = producer->GetOutputInformation(port);
  vtkNew<vtkInformationVector> requests; // one per output port; only `port` asks for anything
  requests->SetNumberOfInformationObjects(producer->GetNumberOfOutputPorts());
  vtkInformation* request = requests->GetInformationObject(port);
  request->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  request->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), pieces);
  request->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
  if (out->Has(SDDP::WHOLE_EXTENT()))
  {
    request->Set(SDDP::UPDATE_EXTENT(), out->Get(SDDP::WHOLE_EXTENT()), 6);
  }
  producer->Update(port, requests);
}

bool GivesRequestedExtents(vtkInformation* input)
{
  return input &&
    !vtkAFPipelineKeys::Announcing(input, vtkAFPipelineKeys::WHOLE_ON_FIRST_PIECE())
       ->Has(vtkAFPipelineKeys::WHOLE_ON_FIRST_PIECE()) &&
    !vtkAFPipelineKeys::HeldData(input);
}

void AskedExtent(vtkInformation* output, const int whole[6], bool translate, int extent[6])
{
  std::copy(whole, whole + 6, extent);
  const int pieces =
    output->Has(SDDP::UPDATE_NUMBER_OF_PIECES()) ? output->Get(SDDP::UPDATE_NUMBER_OF_PIECES()) : 1;
  if (pieces > 1 && translate)
  {
    int from[6];
    std::copy(whole, whole + 6, from);
    vtkNew<vtkExtentTranslator> translator;
    translator->PieceToExtentThreadSafe(output->Get(SDDP::UPDATE_PIECE_NUMBER()), pieces,
                                        output->Has(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS())
                                          ? output->Get(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS())
                                          : 0,
                                        from, extent, vtkExtentTranslator::BLOCK_MODE, 0);
  }
  else if (pieces > 1 && output->Has(SDDP::UPDATE_EXTENT()))
  {
    output->Get(SDDP::UPDATE_EXTENT(), extent);
  }
}

bool AskedNothing(vtkInformation* output)
{
  const int* asked =
    output->Has(SDDP::UPDATE_EXTENT()) ? output->Get(SDDP::UPDATE_EXTENT()) : nullptr;
  return asked && (asked[1] < asked[0] || asked[3] < asked[2] || asked[5] < asked[4]);
}

bool EmptyPieceInput(vtkAlgorithm* algorithm, const char* label, vtkDataObject* input,
                     vtkInformation* request, vtkInformationVector* outputs)
{
  auto* image = vtkImageData::SafeDownCast(input);
  if (image && image->GetNumberOfPoints() > 0)
  {
    return false;
  }
  int pieces = 1;
  RequestedPiece(request, outputs, &pieces);
  if (pieces == 1 || !AskedNothing(outputs->GetInformationObject(0)))
  {
    vtkWarningWithObjectMacro(
      algorithm, << Sentence(label,
                             pieces > 1
                               ? "this rank's input holds none of the volume, so its piece of the "
                                 "output is empty; give the volume from a producer that gives each "
                                 "rank the extent it asks for (a reader), or from AngioFusion's "
                                 "filters"
                               : "the input volume is empty (no voxels), so the output is empty "
                                 "too; check the reader or filter upstream"));
  }
  return true;
}

void AskExtentAsOnePiece(vtkInformation* input, const int extent[6])
{
  input->Set(SDDP::UPDATE_EXTENT(), extent, 6);
  input->Set(SDDP::UPDATE_PIECE_NUMBER(), 0);
  input->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), 1);
  input->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
}

int RequestedPiece(vtkInformation* request, vtkInformationVector* outputs, int* pieces)
{
  // The port the request comes from (a view or filter may ask for any one of several).
  int port = request->Has(vtkExecutive::FROM_OUTPUT_PORT())
    ? request->Get(vtkExecutive::FROM_OUTPUT_PORT())
    : 0;
  port = port >= 0 && port < outputs->GetNumberOfInformationObjects() ? port : 0;
  int piece = 0, count = 1;
  vtkInformation* out =
    outputs->GetNumberOfInformationObjects() ? outputs->GetInformationObject(port) : nullptr;
  if (out && out->Has(SDDP::UPDATE_PIECE_NUMBER()) && out->Has(SDDP::UPDATE_NUMBER_OF_PIECES()))
  {
    piece = out->Get(SDDP::UPDATE_PIECE_NUMBER());
    count = out->Get(SDDP::UPDATE_NUMBER_OF_PIECES());
  }
  if (pieces)
  {
    *pieces = count;
  }
  return count > 1 ? piece : 0;
}

int ProcessInPieces(vtkAlgorithm* algorithm, vtkInformation* request, vtkInformationVector** inputs,
                    vtkInformationVector* outputs, const std::function<int()>& process)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    const int result = process();
    for (int port = 0; port < outputs->GetNumberOfInformationObjects(); ++port)
    {
      vtkInformation* out = outputs->GetInformationObject(port);
      out->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
      out->Set(vtkAFPipelineKeys::WHOLE_ON_FIRST_PIECE(), 1);
    }
    return result;
  }
  int pieces = 1;
  const int piece = RequestedPiece(request, outputs, &pieces);
  if (request->Has(SDDP::REQUEST_UPDATE_EXTENT()))
  {
    // Every output is made for the piece asked of one: mark them all as asked for it, or the
    // executive would execute again when another port is then asked for the same piece.
    for (int port = 0; port < outputs->GetNumberOfInformationObjects(); ++port)
    {
      vtkInformation* out = outputs->GetInformationObject(port);
      out->Set(SDDP::UPDATE_PIECE_NUMBER(), piece);
      out->Set(SDDP::UPDATE_NUMBER_OF_PIECES(), pieces);
      if (!out->Has(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS()))
      {
        out->Set(SDDP::UPDATE_NUMBER_OF_GHOST_LEVELS(), 0);
      }
      if (out->Has(SDDP::WHOLE_EXTENT()) && !out->Has(SDDP::UPDATE_EXTENT()))
      {
        out->Set(SDDP::UPDATE_EXTENT(), out->Get(SDDP::WHOLE_EXTENT()), 6);
      }
    }
    const int result = piece == 0 ? process() : 1;
    RequestInputs(algorithm, inputs, piece, pieces);
    return result;
  }
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA()) && piece != 0)
  {
    for (int port = 0; port < outputs->GetNumberOfInformationObjects(); ++port)
    {
      if (vtkDataObject* data = vtkDataObject::GetData(outputs, port))
      {
        data->Initialize();
      }
    }
    return 1;
  }
  return process();
}

int ProcessRequest(vtkAlgorithm* algorithm, vtkInformation* request, vtkInformationVector** inputs,
                   vtkInformationVector* outputs, const std::function<int()>& process)
{
  return GuardRequest(algorithm, outputs,
                      [&]() -> vtkTypeBool
                      { return ProcessInPieces(algorithm, request, inputs, outputs, process); });
}

int ProcessRequestInExtents(vtkAlgorithm* algorithm, bool& inPieces, vtkInformation* request,
                            vtkInformationVector** inputs, vtkInformationVector* outputs,
                            const std::function<int()>& process)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    inPieces = GivesRequestedExtents(
      inputs[0]->GetNumberOfInformationObjects() ? inputs[0]->GetInformationObject(0) : nullptr);
  }
  if (!inPieces)
  {
    return ProcessRequest(algorithm, request, inputs, outputs, process);
  }
  return GuardRequest(algorithm, outputs,
                      [&]() -> vtkTypeBool
                      {
                        const int result = process();
                        if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
                        {
                          // Any sub-extent: ParaView's pieces on MPI ranks, each from the input
                          // samples it needs.
                          outputs->GetInformationObject(0)->Set(
                            vtkAlgorithm::CAN_PRODUCE_SUB_EXTENT(), 1);
                        }
                        return result;
                      });
}
} // namespace afvtk
