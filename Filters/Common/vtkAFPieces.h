/**
 * @file vtkAFPieces.h
 * @brief How every AngioFusion algorithm runs on ParaView's pieces (MPI ranks of pvbatch or
 * pvserver): the first piece computes the whole result from the whole inputs, every other piece
 * holds empty outputs and computes nothing.
 *
 * This is ParaView's own convention for a reader or filter that does not split its work (its
 * non-parallel readers produce everything on the first rank): the rendering composites each
 * rank's part, so a result held whole by every rank would be drawn once per rank, and a filter
 * that wrote its piece into a whole-sized output would leave holes. The first piece asks each
 * input for all of its data: the whole extent of an image, and of any producer but AngioFusion's
 * own the first of one piece, so that a ParaView filter upstream that splits its work computes it
 * whole on the first rank.
 *
 * Each AngioFusion algorithm routes its requests through ProcessRequest (vtkAFAlgorithm does it
 * for its subclasses); its own RequestInformation, RequestUpdateExtent and RequestData see only
 * the first piece. The exceptions compute the extent they are asked for (each rank its piece, for
 * ParaView's filters; asked as here, the first rank gets the whole volume): the Medical Volume
 * Reader, and the resamplers whose input gives the extents it is asked for
 * (GivesRequestedExtents): Isotropic Resample and Gantry Tilt Correction.
 *
 * @warning A point set or table input that a ParaView filter upstream splits between ranks
 * (ParaView's redistribution) reaches AngioFusion with its first piece only: give such inputs from
 * a producer that does not split them (a reader, AngioFusion's own filters).
 */
#pragma once

#include "AngioFusionCommonModule.h"

#include <functional>
#include <string>

class vtkAlgorithm;
class vtkAlgorithmOutput;
class vtkDataObject;
class vtkInformation;
class vtkInformationVector;

namespace afvtk
{
/// Answer one pipeline request of `algorithm` for the piece its first output is asked for:
/// `process` (the algorithm's own handling of the request) runs for the first piece; for the
/// others the outputs are emptied and the inputs asked for nothing they need to compute. Every
/// output announces that it handles piece requests, so that the executive passes them on.
ANGIOFUSIONCOMMON_EXPORT int ProcessInPieces(vtkAlgorithm* algorithm, vtkInformation* request,
                                             vtkInformationVector** inputs,
                                             vtkInformationVector* outputs,
                                             const std::function<int()>& process);

/// Every AngioFusion algorithm's ProcessRequest: `process` (the superclass's handling of the
/// request, or the class's own steps) for the pieces it computes (ProcessInPieces), with no
/// exception let through to VTK and ParaView (GuardRequest, vtkAFCommon.h).
ANGIOFUSIONCOMMON_EXPORT int ProcessRequest(vtkAlgorithm* algorithm, vtkInformation* request,
                                            vtkInformationVector** inputs,
                                            vtkInformationVector* outputs,
                                            const std::function<int()>& process);

/// ProcessRequest of a filter that computes the extent it is asked for where its input gives the
/// extents asked of it (GivesRequestedExtents of input port 0, decided at each
/// REQUEST_INFORMATION into `inPieces`; its output then announces CAN_PRODUCE_SUB_EXTENT), and
/// otherwise computes the whole on the first piece as every AngioFusion algorithm
/// (ProcessRequest). No exception leaves it (GuardRequest).
ANGIOFUSIONCOMMON_EXPORT int ProcessRequestInExtents(vtkAlgorithm* algorithm, bool& inPieces,
                                                     vtkInformation* request,
                                                     vtkInformationVector** inputs,
                                                     vtkInformationVector* outputs,
                                                     const std::function<int()>& process);

/// Defines `thisClass::ProcessRequest` as afvtk::ProcessRequestInExtents around the superclass's
/// handling, for a filter on vtkImageAlgorithm that computes the extent it is asked for where its
/// input gives the extents asked of it (its bool member InPieces holds the choice). Write it once
/// in the class's source file, after vtkStandardNewMacro.
#define vtkAFProcessRequestInExtentsMacro(thisClass)                                               \
  vtkTypeBool thisClass::ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,    \
                                        vtkInformationVector* outputs)                             \
  {                                                                                                \
    return afvtk::ProcessRequestInExtents(                                                         \
      this, this->InPieces, request, inputs, outputs,                                              \
      [&] { return this->Superclass::ProcessRequest(request, inputs, outputs); });                 \
  }                                                                                                \
  static_assert(true, "a semicolon after the macro")

/// Defines `thisClass::ProcessRequest` as afvtk::ProcessRequest around the superclass's handling,
/// for an algorithm on one of VTK's typed bases (vtkImageAlgorithm, vtkTableAlgorithm ...) that
/// declares the override in its header; vtkAFAlgorithm's subclasses have it already. Write it
/// once in the class's source file, after vtkStandardNewMacro.
#define vtkAFProcessRequestMacro(thisClass)                                                        \
  vtkTypeBool thisClass::ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,    \
                                        vtkInformationVector* outputs)                             \
  {                                                                                                \
    return afvtk::ProcessRequest(                                                                  \
      this, request, inputs, outputs,                                                              \
      [&] { return this->Superclass::ProcessRequest(request, inputs, outputs); });                 \
  }                                                                                                \
  static_assert(true, "a semicolon after the macro")

/// Whether this process computes AngioFusion's results: the first of ParaView's MPI ranks, or the
/// only process. For a request that is made before any piece is asked (RequestInformation that
/// must read data).
ANGIOFUSIONCOMMON_EXPORT bool OnFirstRank();

/// Bring a producer's output up to date as the first piece asks its inputs (its whole extent, the
/// first of as many pieces as there are ranks), so that it is not executed again when the pipeline
/// then asks for it. For a filter that must read an input's data before its own request.
ANGIOFUSIONCOMMON_EXPORT void UpdateAsFirstPiece(vtkAlgorithmOutput* connection);

/// Whether the data arriving on `input` (an input's information) comes in the extents asked of it:
/// not computed whole on the first piece by AngioFusion (WHOLE_ON_FIRST_PIECE) and not held by a
/// trivial producer (which holds what it was given, on whichever rank it was given). A filter
/// that computes sub-extents computes its piece from such an input, else the whole on the first.
ANGIOFUSIONCOMMON_EXPORT bool GivesRequestedExtents(vtkInformation* input);

/// The extent an image output of whole extent `whole` is asked for: for one of several pieces its
/// UPDATE_EXTENT (the executive translates the piece into it once the data is requested), or with
/// `translate` that piece's extent as the executive will translate it (VTK's extent translator,
/// block mode), which a filter needs in RequestUpdateExtent to ask its input for what the piece
/// reads; the whole extent for one piece (ParaView's views and updates may leave an UPDATE_EXTENT
/// of an earlier whole extent there, and a larger extent than asked is always allowed).
ANGIOFUSIONCOMMON_EXPORT void AskedExtent(vtkInformation* output, const int whole[6],
                                          bool translate, int extent[6]);

/// Whether an image output is asked for an empty extent (a piece of ParaView's that holds nothing
/// of the data), for which an empty input is no failure.
ANGIOFUSIONCOMMON_EXPORT bool AskedNothing(vtkInformation* output);

/// Whether the image input of a filter that computes the piece `request` asks for is empty: its
/// output then stays empty (STYLE 10), said by a warning of `algorithm` under `label` unless
/// nothing is asked of this one of several pieces (AskedNothing). An empty volume is most often a reader's failure,
/// and on one of several pieces a producer that holds all of its data on the first.
ANGIOFUSIONCOMMON_EXPORT bool EmptyPieceInput(vtkAlgorithm* algorithm, const char* label,
                                              vtkDataObject* input, vtkInformation* request,
                                              vtkInformationVector* outputs);

/// Ask an input for `extent` as the one piece, so that the executive does not turn the request
/// into the input's own piece of the ranks'.
ANGIOFUSIONCOMMON_EXPORT void AskExtentAsOnePiece(vtkInformation* input, const int extent[6]);

/// The piece (0 ..) a request asks of the output port it comes from, and of how many; 0 of 1 when
/// none was asked.
ANGIOFUSIONCOMMON_EXPORT int RequestedPiece(vtkInformation* request, vtkInformationVector* outputs,
                                            int* pieces = nullptr);
} // namespace afvtk
