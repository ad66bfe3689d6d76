/**
 * @file vtkAFSharedMarch.h
 * @brief The "Over Composite" representation's fused march shared by the ranks of a parallel run
 * (pvbatch or pvserver on N MPI ranks): rank r marches depth segment r of every ray
 * (afDepthSegments.h, rank 0 the nearest) and the segments' images are joined in depth order
 * with the over operator (af::JoinBehind) by a tree of ranks, ending on the first rank, where the
 * image is drawn. The
 * segments start even; after each march the first rank moves their bounds towards equal samples
 * (af::BalanceSegments), so that an orbit's frames share the work evenly.
 *
 * AngioFusion's filters hold their results on the first rank (vtkAFPieces.h); a volume that
 * ParaView split between the ranks (its pieces) is first gathered onto the first rank
 * (GatherPieces). The first rank leads: at the start of every render of the view (which every rank
 * renders together) it sends one order to the others, "nothing" or "march", with the camera, the
 * settings, the transfer table and, when it changed, the volume (its float samples and grid, once
 * per volume). The others march their segment of the same pyramid, planned from the same volume and
 * camera, and send it back. Each rank takes part in the same collectives in the same order,
 * whatever its own march gave: before a volume is sent every rank says whether it could make room
 * for it (if one could not, the first rank marches that view alone, and says so); a rank whose
 * march failed sends an empty segment and says so, and the first rank then draws nothing and
 * reports it.
 */
#pragma once

#include "vtkAFMarchedView.h"

#include "afDepthSegments.h"

#include <vtkNew.h>
#include <vtkType.h>

#include <string>
#include <vector>

class vtkDataArray;
class vtkImageData;
class vtkMultiProcessController;

namespace afvtk
{
class SharedMarch : public MarchShare
{
public:
  SharedMarch();

  /// More than one rank.
  bool Parallel() const { return this->Ranks > 1; }
  /// The first rank (it leads, and draws).
  bool Leads() const { return this->Rank == 0; }

  /// At the start of every render, on every rank (a collective): whether this render's march is
  /// shared, which it is on more than one rank (`holds`: this rank holds a volume to draw). When
  /// ranks but the first hold one, ParaView split the volume between the ranks (its pieces: the
  /// Wavelet, its XML readers, its image filters): Split() then says so, and the ranks gather
  /// the pieces onto the first rank (GatherPieces) before it leads.
  bool Share(bool holds);
  /// Whether the last Share() found the volume split between the ranks.
  bool Split() const { return this->SplitVolume; }
  /// Every rank, after a Share() that found the volume split (a collective): this rank's piece
  /// (the chosen array as its active scalars; null when it holds none) gathered onto the first
  /// rank as one volume, whenever any rank's piece changed (else the one gathered before). Returns
  /// that volume on the first rank (null when no rank holds one, or there is no room for it; a
  /// warning says which), null on the others. Over is not order-free: pieces drawn by their own
  /// ranks and composited by ParaView would blend in no depth order, so each piece is marched
  /// with the others' instead, by depth segments of the whole volume.
  vtkImageData* GatherPieces(vtkImageData* piece);

  // The first rank, around each render: Lead() before it may march (the camera and settings the
  // order will carry), Finish() after it, which tells the others there is nothing to march when
  // no march began.
  void Lead(const af::Mat34& P, const MarchedView::Settings& settings);
  void Finish();

  /// The other ranks, once per render: receive the first rank's order and, when it marches,
  /// march this rank's segment with `view` and send it.
  void Follow(MarchedView& view);

  /// The last shared march: how many ranks marched, and their samples in all.
  int LastRanks() const { return this->MarchedRanks; }
  double LastSamples() const { return this->MarchedSamples; }

  // MarchShare
  void Slices(int slices, int& first, int& last) const override;
  bool Begin(const MarchedView& view) override;
  bool Join(std::vector<float>* rays, int components, double samples, std::string& why) override;

private:
  /// Every rank (a collective): whether any rank's piece (its `scalars`, null when it holds none)
  /// changed since the last gather.
  bool PieceChanged(vtkImageData* piece, vtkDataArray* scalars);

  vtkMultiProcessController* Controller = nullptr;
  int Rank = 0, Ranks = 1;
  // The first rank: the order's camera and settings, whether it was sent this render, and the
  // volume the others hold.
  af::Mat34 Camera = af::Mat34::Zero();
  MarchedView::Settings Order;
  bool Sent = false;
  long long SentVolume = -1;
  long long RefusedVolume = -1; ///< the volume some rank could not hold (said once)
  // Every rank: the values of a segment, for the order being carried out; whether this rank sent
  // its segment.
  int Components = 4;
  vtkIdType Values = 0;
  bool Joined = false;
  bool Planned = false; ///< this rank's pyramid is the first rank's

  // The other ranks: the volume as received.
  vtkNew<vtkImageData> Volume;
  // A volume split between the ranks: whether it is; this rank's piece as last gathered; the
  // whole volume, on the first rank.
  bool SplitVolume = false;
  bool HadPiece = false;
  vtkMTimeType PieceTime = 0;
  vtkNew<vtkImageData> Whole;
  bool WholeHeld = false;
  std::vector<float> Joining, Behind; ///< a rank's joined segments, and the ones behind them
  af::SegmentBounds Segments;         ///< the order's (every rank), balanced by the first rank
  int MarchedRanks = 0;
  double MarchedSamples = 0.0;
};
} // namespace afvtk
