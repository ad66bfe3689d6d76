#include "vtkAFMarchedView.h"

#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"
#include "vtkAFPyramidRecord.h"

#include "afBrickMap.h"
#include "afVolumeGradients.h"

#include <vtkDataArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>

namespace afvtk
{
bool MarchedView::PrepareVolume(vtkImageData* volume, vtkDataArray* scalars)
{
  this->Message = this->Input.Read(volume, scalars);
  if (!this->Message.empty())
  {
    this->VolumeSamples = nullptr;
    return false;
  }
  if (this->Input.Changed() || !this->VolumeSamples)
  {
    const VolumeInput& input = this->Input.Volume();
    this->VolumeSamples = input.Data;
    ++this->Version;
    this->Minimum = static_cast<float>(input.Minimum);
    this->VolumeGrid = this->Input.Grid();
    this->Bricks = af::BuildBrickMap(this->VolumeSamples, this->VolumeGrid);
    this->Gradients.clear(); // made again when Shaded asks for them
    this->Kept.Clear();      // samples of the volume before
    this->KeptKey = {};
    this->LastStillKey = {};
  }
  return true;
}

void MarchedView::SpreadOntoPixels()
{
  if (this->Spread)
  {
    return;
  }
  const int* e = this->DetectorPixels;
  const int components = this->Components;
  this->Pixels.resize(static_cast<std::size_t>(e[1] - e[0] + 1) * (e[3] - e[2] + 1) * components);
  afvtk::ParallelFor(0, e[3] - e[2] + 1,
                     [&](vtkIdType begin, vtkIdType end)
                     {
                       af::UpsampleImage(this->Coarse.data(), this->Geometry, components, e,
                                         static_cast<int>(begin), static_cast<int>(end),
                                         this->Pixels.data());
                     });
  this->Spread = true;
}

MarchedView::Outcome MarchedView::Render(vtkImageData* volume, vtkDataArray* scalars,
                                         const af::Mat34& P, const Settings& s)
{
  const auto start = std::chrono::steady_clock::now();
  this->Message.clear();
  this->Part = af::NearClipPart::Nothing;
  if (!this->PrepareVolume(volume, scalars))
  {
    return Outcome::Failed;
  }

  // The pyramid the warp would make for this camera: linear, the volume's minimum outside.
  this->Params = this->PyramidParamsOf(s);
  // What lies in front of the view's near clipping plane: all of it, or the part the plane cuts.
  this->Message = af::PlanNearClippedPyramid(this->VolumeGrid, P, this->Params, s.NearDepth,
                                             this->Geometry, this->Part);
  if (!this->Message.empty())
  {
    this->Part = af::NearClipPart::Nothing;
    return Outcome::Failed;
  }
  if (this->Part == af::NearClipPart::Nothing)
  {
    return Outcome::Nothing;
  }
  const af::CompositeParams composite = this->MarchCompositing(s);
  this->Message = af::CheckMarch(this->Geometry, this->Params, composite);
  if (!this->Message.empty())
  {
    return Outcome::NeedsPyramid;
  }
  this->Message = af::CheckComposite(composite);
  if (!this->Message.empty())
  {
    return Outcome::Failed;
  }

  // March the rays (this process's depth segment of them in a parallel run), rows in parallel.
  const af::PyramidGeometry& pyramid = this->Geometry;
  const int components = af::CompositeComponents(composite.Mode);
  const bool coarse = pyramid.PixelStep > 1;
  std::vector<float>& rays = coarse ? this->Coarse : this->Pixels;
  MarchShare* share = s.Share && s.Share->Begin(*this) ? s.Share : nullptr;
  const std::size_t samples = this->MarchRays(composite, share, s.KeepSamples, rays);
  if (share && !share->Join(&rays, components, static_cast<double>(samples), this->Message))
  {
    return Outcome::Failed;
  }
  this->RaysElapsed =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  // Onto every view pixel the rays span (now, or when asked).
  af::DetectorExtent(pyramid, s.ImageSize, this->DetectorPixels);
  this->Components = components;
  this->Spread = !coarse;
  if (coarse && s.SpreadOntoPixels)
  {
    this->SpreadOntoPixels();
  }
  this->RayCount = static_cast<double>(pyramid.Width()) * pyramid.Height();
  this->SampleCount = static_cast<double>(samples);
  this->Elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return Outcome::Rendered;
}

af::PyramidParams MarchedView::PyramidParamsOf(const Settings& s) const
{
  af::PyramidParams params;
  params.ImageSize[0] = s.ImageSize[0];
  params.ImageSize[1] = s.ImageSize[1];
  params.Interpolation = af::Kernel::Linear;
  params.Antialiasing = s.Antialiasing;
  params.PixelStep = s.PixelStep;
  params.SliceSpacing = s.SliceSpacing;
  params.Fill = this->Minimum;
  params.EndAtOuterSamples = s.EndAtOuterSamples;
  return params;
}

af::CompositeParams MarchedView::MarchCompositing(const Settings& s)
{
  // A radiograph integrates the volume alone (as Over Projection does it on the warped pyramid);
  // Shaded takes the volume's own gradients (as Over Projection's SourceVolume gives them).
  af::CompositeParams composite = s.Composite;
  if (composite.Mode == af::CompositeMode::Shaded)
  {
    if (this->Gradients.empty())
    {
      this->Gradients.resize(3 * af::VoxelCount(this->VolumeGrid));
      afvtk::ParallelFor(0, this->VolumeGrid.Dimensions[2],
                         [&](vtkIdType begin, vtkIdType end)
                         {
                           af::VolumeGradients(this->VolumeSamples, this->VolumeGrid,
                                               static_cast<int>(begin), static_cast<int>(end),
                                               this->Gradients.data());
                         });
    }
    if (this->Bricks.Gradients.empty())
    {
      af::AddBrickedGradients(this->Bricks, this->Gradients.data(), this->VolumeGrid);
    }
    composite.SourceGradient = this->Gradients.data();
    composite.SourceGrid = this->VolumeGrid;
  }
  if (composite.Mode == af::CompositeMode::Additive)
  {
    composite.AdditiveVolume = this->VolumeGrid;
    composite.AdditiveEndsAtOuterSamples = this->Params.EndAtOuterSamples;
  }
  return composite;
}

bool MarchedView::SamplingKey::Same(const SamplingKey& o) const
{
  if (!this->Set || !o.Set || this->PixelStep != o.PixelStep ||
      this->Supersampling != o.Supersampling || this->I0 != o.I0 || this->I1 != o.I1 ||
      this->J0 != o.J0 || this->J1 != o.J1 || this->Slices != o.Slices || this->Fill != o.Fill ||
      this->EndAtOuterSamples != o.EndAtOuterSamples || this->Version != o.Version)
  {
    return false;
  }
  const auto near = [](double a, double b, double size) { return std::abs(a - b) <= 1e-7 * size; };
  const double size = this->P.cwiseAbs().maxCoeff();
  for (int i = 0; i < 12; ++i)
  {
    if (!near(this->P(i / 4, i % 4), o.P(i / 4, i % 4), size))
    {
      return false;
    }
  }
  return near(this->FarDepth, o.FarDepth, std::abs(this->FarDepth)) &&
    near(this->NearDepth, o.NearDepth, std::abs(this->NearDepth));
}

MarchedView::SamplingKey MarchedView::SamplesKey() const
{
  const af::PyramidGeometry& g = this->Geometry;
  SamplingKey key;
  key.Set = true;
  key.P = g.P;
  key.PixelStep = g.PixelStep;
  key.Supersampling = g.Supersampling;
  key.I0 = g.I0;
  key.I1 = g.I1;
  key.J0 = g.J0;
  key.J1 = g.J1;
  key.Slices = g.Slices;
  key.FarDepth = g.FarDepth;
  key.NearDepth = g.NearDepth;
  key.Fill = this->Params.Fill;
  key.EndAtOuterSamples = this->Params.EndAtOuterSamples;
  key.Version = this->Version;
  return key;
}

std::size_t MarchedView::MarchRays(const af::CompositeParams& composite, MarchShare* share,
                                   bool keep, std::vector<float>& rays)
{
  const af::PyramidGeometry& pyramid = this->Geometry;
  const int components = af::CompositeComponents(composite.Mode);
  std::atomic<std::size_t> samples{ 0 };
  try
  {
    const af::CompositeTables tables = af::PrepareComposite(composite);
    af::RayMarch march(this->VolumeSamples, this->VolumeGrid, this->Bricks, pyramid, this->Params,
                       composite, tables);
    if (share)
    {
      int first = 0, last = 0;
      share->Slices(pyramid.Slices, first, last);
      march.MarchSlices(first, last);
    }
    else
    {
      // The same rays as the kept march's: read its samples (a transfer-function edit). Else a
      // still march of the same rays as the last still one keeps its own: the view is being
      // looked at, not orbited (keeping costs a new view about a seventh more).
      const SamplingKey key = this->SamplesKey();
      const bool read = key.Same(this->KeptKey) && march.ReadKeptSamples(this->Kept);
      if (!read && keep && key.Same(this->LastStillKey))
      {
        march.KeepSamples(this->Kept);
        this->KeptKey = key;
      }
      if (keep)
      {
        this->LastStillKey = key;
      }
    }
    rays.resize(static_cast<std::size_t>(pyramid.Width()) * pyramid.Height() * components);
    afvtk::ParallelFor(0, pyramid.Height(), 4,
                       [&](vtkIdType begin, vtkIdType end) {
                         samples +=
                           march.Rows(static_cast<int>(begin), static_cast<int>(end), rays.data());
                       });
  }
  catch (...)
  {
    if (share)
    {
      std::string ignored; // the exception says what went wrong here
      share->Join(nullptr, components, 0.0, ignored);
    }
    throw;
  }
  return samples.load();
}
} // namespace afvtk

namespace afvtk
{
bool MarchedView::Warp(vtkImageData* output)
{
  output->Initialize();
  if (this->Part == af::NearClipPart::Nothing || !this->VolumeSamples)
  {
    return false;
  }
  const af::PyramidGeometry& pyramid = this->Geometry;
  // The samples the kernel reads: the voxels, or their blurred copy (a feather).
  const std::vector<float> prepared = af::PreparePyramidInput(
    this->VolumeSamples, this->VolumeGrid, pyramid, this->Params,
    [](std::size_t count, const std::function<void(std::size_t, std::size_t)>& work)
    {
      afvtk::ParallelFor(0, static_cast<vtkIdType>(count),
                         [&](vtkIdType begin, vtkIdType end)
                         { work(static_cast<std::size_t>(begin), static_cast<std::size_t>(end)); });
    });
  const float* samples = prepared.empty() ? this->VolumeSamples : prepared.data();
  const af::BrickMap* bricks = prepared.empty() && !this->Bricks.Voxels.empty() ? &this->Bricks : nullptr;
  vtkNew<vtkFloatArray> values;
  values->SetName(this->Input.Volume().ArrayName.c_str());
  values->SetNumberOfTuples(static_cast<vtkIdType>(pyramid.Width()) * pyramid.Height() *
                            pyramid.Slices);
  float* result = values->GetPointer(0);
  afvtk::ParallelFor(0, pyramid.Slices,
                     [&](vtkIdType begin, vtkIdType end)
                     {
                       af::ResamplePyramidSlices(samples, this->VolumeGrid, pyramid, this->Params,
                                                 static_cast<int>(begin), static_cast<int>(end),
                                                 result, bricks);
                     });
  output->SetExtent(pyramid.I0, pyramid.I1, pyramid.J0, pyramid.J1, 0, pyramid.Slices - 1);
  output->SetOrigin(0.0, 0.0, 0.0);
  output->SetSpacing(pyramid.PixelStep, pyramid.PixelStep, 1.0);
  output->GetPointData()->SetScalars(values);
  PyramidRecord record;
  record.Geometry = pyramid;
  record.ImageSize = { this->Params.ImageSize[0], this->Params.ImageSize[1] };
  record.Interpolation = af::KernelName(this->Params.Interpolation);
  record.HasVolume = true;
  record.Volume = this->VolumeGrid;
  record.VolumeEndsAtOuterSamples = this->Params.EndAtOuterSamples;
  WritePyramidRecord(record, output);
  return true;
}
} // namespace afvtk
