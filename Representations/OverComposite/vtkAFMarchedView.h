/**
 * @file vtkAFMarchedView.h
 * @brief The "Over Composite" representation's fused path for a volume in the view's own camera:
 * the camera's pyramid planned, its rays marched through the volume (afRayMarching.h) and the
 * premultiplied image interpolated onto the view's pixels, with the volume's float copy and brick
 * map kept until the volume changes.
 *
 * It renders what Perspective Pyramid followed by Over Projection render on the same settings
 * (linear kernel, the volume's minimum outside), without a materialised pyramid, whenever
 * af::CheckMarch allows; otherwise Render() says so and the representation warps the pyramid.
 *
 * The camera may stand beside or inside the volume: the pyramid then runs from the view's near
 * clipping plane (afNearClip.h), and where its settings need the pyramid itself, Warp()
 * materialises that cut pyramid (Perspective Pyramid refuses a volume reaching behind the camera).
 */
#pragma once

#include "afNearClip.h"
#include "afRayMarching.h"
#include "vtkAFImageInput.h"

#include <vtkType.h>

#include <string>
#include <vector>

class vtkDataArray;
class vtkImageData;

namespace afvtk
{
/// What the processes of a parallel run do around each one's share of a march (one depth segment
/// of every ray, afDepthSegments.h): vtkAFSharedMarch.h.
class MarchShare
{
public:
  virtual ~MarchShare() = default;
  /// The depth segment this process marches of a pyramid's `slices`: [first, last], nearest last.
  virtual void Slices(int slices, int& first, int& last) const = 0;
  /// Called once the march is certain (the volume read, the pyramid planned and its settings
  /// checked), before it starts; false when it is not shared after all (this process then
  /// marches every slice, and Join is not called).
  virtual bool Begin(const class MarchedView& view) = 0;
  /// This process's segment of the rays (null when its march failed) and its samples in; on the
  /// first process the whole rays' image out, in place. False (and the reason in `why`) when a
  /// process failed.
  virtual bool Join(std::vector<float>* rays, int components, double samples, std::string& why) = 0;
};

class MarchedView
{
public:
  struct Settings
  {
    int ImageSize[2] = { 0, 0 }; ///< the view's pixels
    int PixelStep = 1;           ///< view pixels per ray (0 automatic)
    double SliceSpacing = 0.0; ///< mm between the rays' samples (0: the volume's smallest spacing)
    /// At a pixel step: spread the rays onto every view pixel (bilinearly) at once; false leaves
    /// that to SpreadOntoPixels() (an interactive frame drawn from its rays by the texture).
    bool SpreadOntoPixels = true;
    af::Antialias Antialiasing = af::Antialias::Supersampled;
    bool EndAtOuterSamples = false; ///< the volume ends at its outer sample centres (else faces)
    double NearDepth = 0.0;      ///< the view's near clipping plane, mm in front of the camera (> 0)
    af::CompositeParams Composite; ///< its table already made
    /// A parallel run: this process's share of the march, and how the shares are joined (null:
    /// the whole march, here).
    MarchShare* Share = nullptr;
    /// A still frame: one of the same rays as the last still frame keeps its samples, so that
    /// the next march of those rays with other maps (a transfer-function edit) reads them
    /// instead of interpolating them again (an interactive frame neither keeps nor frees them).
    bool KeepSamples = false;
  };
  enum class Outcome
  {
    Rendered,
    NeedsPyramid, ///< the settings need the materialised pyramid (Why() says which)
    Failed,       ///< bad input or camera (Why() says what to fix)
    Nothing       ///< nothing of the volume lies in front of the near plane and in the view
  };

  /// Render `scalars` of `volume` (its active scalars when null) under P. The image covers
  /// DetectorExtent() of the planned pyramid: premultiplied RGBA, or one value a pixel for
  /// Additive.
  Outcome Render(vtkImageData* volume, vtkDataArray* scalars, const af::Mat34& P,
                 const Settings& settings);
  /// After Render() said NeedsPyramid: the planned pyramid's samples and record, as Perspective
  /// Pyramid writes them, into `pyramid` (for Over Projection). False when nothing was planned.
  bool Warp(vtkImageData* pyramid);
  /// Whether the last plan was cut by the near plane (the camera beside or inside the volume).
  bool Cut() const { return this->Part == af::NearClipPart::Cut; }

  const std::string& Why() const { return this->Message; }
  const af::PyramidGeometry& Pyramid() const { return this->Geometry; }
  /// The image over every pixel of Extent() (call SpreadOntoPixels() first after a render that
  /// left it to later); the rays themselves, one per PixelStep-th pixel of Pyramid(), in rows.
  const std::vector<float>& Image() const { return this->Pixels; }
  const std::vector<float>& RayImage() const
  {
    return this->Geometry.PixelStep > 1 ? this->Coarse : this->Pixels; // (one ray a pixel at step 1)
  }
  /// Spread the last rendering's rays onto every view pixel, if that is not done yet.
  void SpreadOntoPixels();
  const int* Extent() const { return this->DetectorPixels; }
  /// The volume as the last Render() read it: its samples as float and its grid.
  const float* Voxels() const { return this->VolumeSamples; }
  const af::GridGeometry& Grid() const { return this->VolumeGrid; }
  const std::string& ArrayName() const { return this->Input.Volume().ArrayName; }
  /// Counts the volumes read: it changes whenever Voxels() and Grid() do.
  long long VolumeVersion() const { return this->Version; }
  /// Rays and samples of the last rendering, its time in seconds, and the part of it up to the
  /// rays' end (before they are spread onto every view pixel: what scales with their number).
  double Rays() const { return this->RayCount; }
  double Samples() const { return this->SampleCount; }
  double Seconds() const { return this->Elapsed; }
  double RaysSeconds() const { return this->RaysElapsed; }

private:
  /// The volume (`scalars`, else its active scalars) as float and its brick map, made again only
  /// when the volume changed.
  bool PrepareVolume(vtkImageData* volume, vtkDataArray* scalars);
  /// The pyramid the warp would make for the settings' camera: linear, the volume's minimum
  /// outside.
  af::PyramidParams PyramidParamsOf(const Settings& s) const;
  /// The settings' compositing with what the march takes from the volume: its own gradients
  /// (Shaded, made once per volume) and its grid (Additive integrates the volume alone).
  af::CompositeParams MarchCompositing(const Settings& s);
  /// March the planned pyramid's rays into `rays` (this process's depth segment of them when
  /// `share` is given), rows in parallel; the samples marched. An exception still joins the share
  /// (with nothing), then passes on.
  std::size_t MarchRays(const af::CompositeParams& composite, MarchShare* share, bool keep,
                        std::vector<float>& rays);
  /// What a march's samples are taken of: the planned pyramid, its fill and edges, the volume.
  struct SamplingKey
  {
    bool Set = false;
    af::Mat34 P = af::Mat34::Zero();
    int PixelStep = 0, Supersampling = 0, I0 = 0, I1 = -1, J0 = 0, J1 = -1, Slices = 0;
    double FarDepth = 0.0, NearDepth = 0.0;
    float Fill = 0.0f;
    bool EndAtOuterSamples = false;
    long long Version = 0;
    /// The same samples: the same integers, and the camera and depths the same to a few parts
    /// in 10^8 of their size (two renders of one view in ParaView, a screenshot's among them,
    /// may round the camera differently there; the samples then lie within 1e-4 mm of each
    /// other).
    bool Same(const SamplingKey& other) const;
  };
  SamplingKey SamplesKey() const;

  std::string Message;
  af::PyramidGeometry Geometry;
  af::PyramidParams Params; ///< the last plan's
  af::NearClipPart Part = af::NearClipPart::Nothing;
  std::vector<float> Pixels, Coarse;
  int Components = 1;
  bool Spread = true; ///< Pixels holds the last rendering
  int DetectorPixels[4] = { 0, -1, 0, -1 };
  double RayCount = 0, SampleCount = 0, Elapsed = 0, RaysElapsed = 0;
  // The volume read once, and what is made of it.
  VolumeInputCache Input;
  const float* VolumeSamples = nullptr;
  long long Version = 0;
  float Minimum = 0.0f;
  af::GridGeometry VolumeGrid;
  af::BrickMap Bricks;
  std::vector<float> Gradients; ///< the volume's own (Shaded), kept with it
  af::KeptSamples Kept;         ///< the last still march's samples (Settings::KeepSamples)
  SamplingKey KeptKey;          ///< of the march that kept them
  SamplingKey LastStillKey;     ///< of the last still march
};
} // namespace afvtk
