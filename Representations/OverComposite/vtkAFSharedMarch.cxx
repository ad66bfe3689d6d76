#include "vtkAFSharedMarch.h"

#include "vtkAFCommon.h"
#include "vtkAFImageInput.h"

#include <vtkCommunicator.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkMatrix3x3.h>
#include <vtkMultiProcessController.h>
#include <vtkMultiProcessStream.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkTimerLog.h>

#include <algorithm>
#include <array>
#include <sstream>

namespace afvtk
{
namespace
{
enum Kind
{
  NothingToMarch = 0,
  March = 1
};

/// The tags of the segments' images sent between ranks, and of a split volume's pieces.
constexpr int SegmentTag = 48713;
constexpr int PieceTag = 48714;

/// The settings a segment's march depends on, in the order's stream (Share and SpreadOntoPixels
/// stay each rank's own).
void Write(vtkMultiProcessStream& out, const af::Mat34& P, const MarchedView::Settings& s)
{
  for (int i = 0; i < 12; ++i)
  {
    out << P(i / 4, i % 4);
  }
  out << s.ImageSize[0] << s.ImageSize[1] << s.PixelStep << s.SliceSpacing
      << static_cast<int>(s.Antialiasing) << s.EndAtOuterSamples << s.NearDepth;
  const af::CompositeParams& p = s.Composite;
  out << static_cast<int>(p.Mode) << p.AdditiveOffset << p.Preintegrated << p.Ambient << p.Diffuse
      << p.Specular << p.SpecularPower << p.TerminationTransmittance;
  out << static_cast<int>(p.Lights.size());
  for (const af::CompositeLight& light : p.Lights)
  {
    out << light.AtViewer << light.Direction(0) << light.Direction(1) << light.Direction(2)
        << light.Intensity;
  }
  const af::TransferTable& t = p.Table;
  out << t.Minimum << t.Maximum << t.UnitDistance;
  for (const std::vector<float>* values : { &t.Colour, &t.Opacity })
  {
    // (An empty array, as Additive's, is its count alone: the stream takes no empty array.)
    std::vector<float> copy = *values;
    out << static_cast<int>(copy.size());
    if (!copy.empty())
    {
      out.Push(copy.data(), static_cast<unsigned int>(copy.size()));
    }
  }
}

void Read(vtkMultiProcessStream& in, af::Mat34& P, MarchedView::Settings& s)
{
  for (int i = 0; i < 12; ++i)
  {
    in >> P(i / 4, i % 4);
  }
  int antialiasing = 0, mode = 0, lights = 0;
  in >> s.ImageSize[0] >> s.ImageSize[1] >> s.PixelStep >> s.SliceSpacing >> antialiasing >>
    s.EndAtOuterSamples >> s.NearDepth;
  s.Antialiasing = static_cast<af::Antialias>(antialiasing);
  af::CompositeParams& p = s.Composite;
  in >> mode >> p.AdditiveOffset >> p.Preintegrated >> p.Ambient >> p.Diffuse >> p.Specular >>
    p.SpecularPower >> p.TerminationTransmittance;
  p.Mode = static_cast<af::CompositeMode>(mode);
  in >> lights;
  p.Lights.assign(std::max(0, lights), af::CompositeLight());
  for (af::CompositeLight& light : p.Lights)
  {
    in >> light.AtViewer >> light.Direction(0) >> light.Direction(1) >> light.Direction(2) >>
      light.Intensity;
  }
  af::TransferTable& t = p.Table;
  in >> t.Minimum >> t.Maximum >> t.UnitDistance;
  for (std::vector<float>* values : { &t.Colour, &t.Opacity })
  {
    int count = 0;
    in >> count;
    values->clear();
    if (count > 0)
    {
      float* array = nullptr;
      unsigned int size = 0;
      in.Pop(array, size);
      values->assign(array, array + size);
      delete[] array;
    }
  }
}

void WriteGrid(vtkMultiProcessStream& out, const af::GridGeometry& g, const std::string& name)
{
  for (int a = 0; a < 3; ++a)
  {
    out << g.Dimensions[a] << g.Origin(a) << g.Spacing(a);
  }
  for (int i = 0; i < 9; ++i)
  {
    out << g.Direction(i / 3, i % 3);
  }
  out << name;
}

/// The received grid as `volume`'s, with a float array of its samples to receive into; null
/// (and `volume` empty) when there is no room for it.
float* ReadGrid(vtkMultiProcessStream& in, vtkImageData* volume)
{
  int dimensions[3];
  af::Vec3 origin, spacing;
  af::Mat3 direction;
  for (int a = 0; a < 3; ++a)
  {
    in >> dimensions[a] >> origin(a) >> spacing(a);
  }
  for (int i = 0; i < 9; ++i)
  {
    in >> direction(i / 3, i % 3);
  }
  std::string name;
  in >> name;
  volume->Initialize();
  const vtkIdType count = static_cast<vtkIdType>(dimensions[0]) * dimensions[1] * dimensions[2];
  auto samples = vtkSmartPointer<vtkFloatArray>::Take(afvtk::NewLargeFloatArray(count));
  if (!samples)
  {
    return nullptr;
  }
  afvtk::SetImageGeometry(volume, dimensions, origin, spacing, direction);
  samples->SetName(name.c_str());
  volume->GetPointData()->SetScalars(samples);
  return samples->GetPointer(0);
}
} // namespace

SharedMarch::SharedMarch()
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    this->Controller = controller;
    this->Rank = controller->GetLocalProcessId();
    this->Ranks = controller->GetNumberOfProcesses();
  }
  this->Segments = af::EvenSegments(this->Ranks);
}

void SharedMarch::Slices(int slices, int& first, int& last) const
{
  af::SegmentSlices(slices, this->Segments, this->Rank, first, last);
}

bool SharedMarch::Share(bool holds)
{
  if (!this->Parallel())
  {
    return false;
  }
  const int mine = !this->Leads() && holds ? 1 : 0;
  int others = 0;
  this->Controller->AllReduce(&mine, &others, 1, vtkCommunicator::SUM_OP);
  this->SplitVolume = others > 0;
  return true;
}

namespace
{
/// What the first rank learns of the pieces from their headers: each rank's extent (empty when
/// it holds none), the whole extent they tile, the array's components and name, and whether the
/// pieces agree on the components.
struct PieceLayout
{
  std::vector<std::array<int, 6>> Extents;
  int Whole[6] = { 0, -1, 0, -1, 0, -1 };
  int Components = 0;
  std::string Name;
  bool Agree = true;

  static vtkIdType Points(const int* e)
  {
    return e[1] < e[0]
      ? 0
      : static_cast<vtkIdType>(e[1] - e[0] + 1) * (e[3] - e[2] + 1) * (e[5] - e[4] + 1);
  }
};

/// A rank's piece announced to the first: whether it holds one, then its extent, grid, and its
/// array's components and name.
vtkMultiProcessStream PieceHeader(vtkImageData* piece, vtkDataArray* scalars)
{
  vtkMultiProcessStream header;
  header << static_cast<int>(scalars != nullptr);
  if (scalars)
  {
    const int* extent = piece->GetExtent();
    const double* origin = piece->GetOrigin();
    const double* spacing = piece->GetSpacing();
    const double* direction = piece->GetDirectionMatrix()->GetData();
    for (int i = 0; i < 6; ++i)
    {
      header << extent[i];
    }
    for (int i = 0; i < 3; ++i)
    {
      header << origin[i] << spacing[i];
    }
    for (int i = 0; i < 9; ++i)
    {
      header << direction[i];
    }
    header << scalars->GetNumberOfComponents()
           << std::string(scalars->GetName() ? scalars->GetName() : "");
  }
  return header;
}

/// The first rank: every rank's header read into the layout; the whole volume takes the first
/// piece's grid (the pieces of one image share it).
PieceLayout ReadHeaders(std::vector<vtkMultiProcessStream>& headers, vtkImageData* whole)
{
  PieceLayout layout;
  layout.Extents.assign(headers.size(), { 0, -1, 0, -1, 0, -1 });
  bool first = true;
  for (std::size_t r = 0; r < headers.size(); ++r)
  {
    vtkMultiProcessStream& in = headers[r];
    int held = 0;
    in >> held;
    if (!held)
    {
      continue;
    }
    std::array<int, 6>& e = layout.Extents[r];
    for (int& v : e)
    {
      in >> v;
    }
    double origin[3], spacing[3], direction[9];
    for (int i = 0; i < 3; ++i)
    {
      in >> origin[i] >> spacing[i];
    }
    for (double& d : direction)
    {
      in >> d;
    }
    int components = 0;
    std::string name;
    in >> components >> name;
    if (first)
    {
      whole->SetOrigin(origin);
      whole->SetSpacing(spacing);
      whole->SetDirectionMatrix(direction);
      layout.Components = components;
      layout.Name = name;
      std::copy(e.begin(), e.end(), layout.Whole);
      first = false;
    }
    for (int a = 0; a < 3; ++a)
    {
      layout.Whole[2 * a] = std::min(layout.Whole[2 * a], e[2 * a]);
      layout.Whole[2 * a + 1] = std::max(layout.Whole[2 * a + 1], e[2 * a + 1]);
    }
    layout.Agree = layout.Agree && components == layout.Components;
  }
  return layout;
}

/// The first rank: room for the whole volume as float (`values`) and for the largest piece
/// another rank sends (`received`); false, and a warning, where there is none.
bool MakeRoom(const PieceLayout& layout, vtkSmartPointer<vtkFloatArray>& values,
              std::vector<float>& received)
{
  const vtkIdType points = PieceLayout::Points(layout.Whole);
  bool room = layout.Agree;
  if (points > 0 && room)
  {
    values = vtkSmartPointer<vtkFloatArray>::Take(
      afvtk::NewLargeFloatArray(points * static_cast<vtkIdType>(layout.Components)));
    room = values != nullptr;
    if (values)
    {
      values->SetNumberOfComponents(layout.Components);
      values->SetNumberOfTuples(points);
      values->SetName(layout.Name.c_str());
    }
  }
  vtkIdType largest = 0;
  for (std::size_t r = 1; r < layout.Extents.size(); ++r)
  {
    largest = std::max(largest, PieceLayout::Points(layout.Extents[r].data()) * layout.Components);
  }
  try
  {
    received.resize(room ? static_cast<std::size_t>(largest) : 0);
  }
  catch (const std::bad_alloc&)
  {
    room = false;
  }
  if (points > 0 && !room)
  {
    vtkGenericWarningMacro("Over Composite: the first rank could not make room for the "
                           "volume's pieces gathered from every rank ("
                           << ((4 * points * std::max(layout.Components, 1)) >> 20)
                           << " MB as float), or they disagree; nothing is drawn.");
  }
  return room && points > 0;
}

/// A piece's values as float: in place, or converted into `converted`; null when there is no room
/// to convert them.
const float* FloatValues(vtkDataArray* scalars, vtkFloatArray* converted)
{
  if (auto* floats = vtkFloatArray::SafeDownCast(scalars))
  {
    return floats->GetPointer(0);
  }
  converted->DeepCopy(scalars);
  return converted->GetNumberOfValues() == scalars->GetNumberOfValues() ? converted->GetPointer(0)
                                                                        : nullptr;
}

/// The first rank: a piece's values (`from`, x fastest over extent `e`) written row by row into
/// the whole volume's (pieces that share points write the same values).
void PlacePiece(const PieceLayout& layout, const std::array<int, 6>& e, const float* from,
                float* to)
{
  const int* whole = layout.Whole;
  const int components = layout.Components;
  const int wx = whole[1] - whole[0] + 1, wy = whole[3] - whole[2] + 1;
  const int nx = e[1] - e[0] + 1, ny = e[3] - e[2] + 1, nz = e[5] - e[4] + 1;
  for (int k = 0; k < nz; ++k)
  {
    for (int j = 0; j < ny; ++j)
    {
      const vtkIdType at =
        ((static_cast<vtkIdType>(e[4] + k - whole[4]) * wy + (e[2] + j - whole[2])) * wx +
         (e[0] - whole[0])) *
        components;
      std::copy(from + (static_cast<vtkIdType>(k) * ny + j) * nx * components,
                from + (static_cast<vtkIdType>(k) * ny + j + 1) * nx * components, to + at);
    }
  }
}
} // namespace

bool SharedMarch::PieceChanged(vtkImageData* piece, vtkDataArray* scalars)
{
  const bool has = scalars != nullptr;
  const vtkMTimeType time = has ? std::max(piece->GetMTime(), scalars->GetMTime()) : 0;
  const int changed = has != this->HadPiece || time != this->PieceTime ? 1 : 0;
  this->HadPiece = has;
  this->PieceTime = time;
  int anyChanged = 0;
  this->Controller->AllReduce(&changed, &anyChanged, 1, vtkCommunicator::MAX_OP);
  return anyChanged != 0;
}

vtkImageData* SharedMarch::GatherPieces(vtkImageData* piece)
{
  // Gather only when some rank's piece changed since the last gather.
  vtkDataArray* scalars = piece ? piece->GetPointData()->GetScalars() : nullptr;
  scalars = scalars && piece->GetNumberOfPoints() > 0 ? scalars : nullptr;
  if (!this->PieceChanged(piece, scalars))
  {
    return this->Leads() && this->WholeHeld ? this->Whole.GetPointer() : nullptr;
  }
  vtkTimerLog::MarkStartEvent("Over Composite: gather the volume's pieces");
  // Each rank's piece announced; the first rank makes room for the whole volume.
  std::vector<vtkMultiProcessStream> headers;
  this->Controller->Gather(PieceHeader(piece, scalars), headers, 0);
  PieceLayout layout;
  vtkSmartPointer<vtkFloatArray> values;
  std::vector<float> received; // the first rank: each other rank's piece as it arrives
  bool room = true;
  if (this->Leads())
  {
    this->Whole->Initialize();
    this->WholeHeld = false;
    layout = ReadHeaders(headers, this->Whole);
    room = MakeRoom(layout, values, received);
  }
  // This rank's values as float, then every rank able to take part, or none sends.
  vtkNew<vtkFloatArray> converted;
  const float* mine = scalars ? FloatValues(scalars, converted) : nullptr;
  const int able = room && (!scalars || mine) ? 1 : 0;
  int everyone = 0;
  this->Controller->AllReduce(&able, &everyone, 1, vtkCommunicator::MIN_OP);
  if (!everyone || !this->Leads())
  {
    if (!everyone && this->Leads() && room)
    {
      vtkGenericWarningMacro("Over Composite: a rank could not convert its piece of the volume "
                             "to float; nothing is drawn.");
    }
    if (everyone && scalars)
    {
      this->Controller->Send(mine, piece->GetNumberOfPoints() * scalars->GetNumberOfComponents(), 0,
                             PieceTag);
    }
    vtkTimerLog::MarkEndEvent("Over Composite: gather the volume's pieces");
    return nullptr;
  }
  // The first rank: every piece written into the whole extent; where ParaView's pieces would not
  // tile it, the gap holds zeros.
  vtkIdType held = 0;
  for (const std::array<int, 6>& e : layout.Extents)
  {
    held += PieceLayout::Points(e.data());
  }
  if (held < values->GetNumberOfTuples())
  {
    std::fill_n(values->GetPointer(0), values->GetNumberOfValues(), 0.0f);
  }
  for (int r = 0; r < this->Ranks; ++r)
  {
    const std::array<int, 6>& e = layout.Extents[static_cast<std::size_t>(r)];
    if (e[1] < e[0])
    {
      continue;
    }
    const float* from = mine;
    if (r != 0)
    {
      this->Controller->Receive(received.data(), PieceLayout::Points(e.data()) * layout.Components,
                                r, PieceTag);
      from = received.data();
    }
    PlacePiece(layout, e, from, values->GetPointer(0));
  }
  this->Whole->SetExtent(layout.Whole);
  this->Whole->GetPointData()->SetScalars(values);
  this->Whole->Modified();
  this->WholeHeld = true;
  vtkTimerLog::MarkEndEvent("Over Composite: gather the volume's pieces");
  return this->Whole;
}

void SharedMarch::Lead(const af::Mat34& P, const MarchedView::Settings& settings)
{
  this->Camera = P;
  this->Order = settings;
  this->Order.Share = nullptr;
  this->Components = af::CompositeComponents(settings.Composite.Mode);
}

void SharedMarch::Finish()
{
  if (this->Parallel() && this->Leads() && !this->Sent)
  {
    vtkMultiProcessStream order;
    order << static_cast<int>(NothingToMarch);
    this->Controller->Broadcast(order, 0);
  }
  this->Sent = false;
}

bool SharedMarch::Begin(const MarchedView& view)
{
  const af::PyramidGeometry& pyramid = view.Pyramid();
  const vtkIdType values =
    static_cast<vtkIdType>(pyramid.Width()) * pyramid.Height() * this->Components;
  this->Joined = false;
  if (!this->Leads())
  {
    // The order came first: the same volume, camera and settings plan the same pyramid here, or
    // this rank's segment cannot be joined (Join sends an empty one and says so).
    this->Planned = values == this->Values;
    return true;
  }
  this->Values = values;
  this->Planned = true;
  // The volume once per volume: its float samples after the order.
  const bool volume = view.VolumeVersion() != this->SentVolume;
  vtkMultiProcessStream order;
  order << static_cast<int>(March) << volume;
  if (volume)
  {
    WriteGrid(order, view.Grid(), view.ArrayName());
  }
  Write(order, this->Camera, this->Order);
  order << static_cast<vtkTypeInt64>(this->Values);
  order.Push(this->Segments.data(), static_cast<unsigned int>(this->Segments.size()));
  this->Controller->Broadcast(order, 0);
  this->Sent = true;
  if (volume)
  {
    // Every rank makes room for the volume first, or none is sent.
    const std::size_t voxels = af::VoxelCount(view.Grid());
    const int ready = 1;
    int all = 0;
    this->Controller->AllReduce(&ready, &all, 1, vtkCommunicator::MIN_OP);
    if (!all)
    {
      if (this->RefusedVolume != view.VolumeVersion())
      {
        this->RefusedVolume = view.VolumeVersion();
        vtkGenericWarningMacro("Over Composite: a rank could not make room for the volume ("
                               << (4 * voxels >> 20) << " MB as float); its views are marched on "
                               << "the first rank alone.");
      }
      return false;
    }
    this->Controller->Broadcast(const_cast<float*>(view.Voxels()), static_cast<vtkIdType>(voxels),
                                0);
    this->SentVolume = view.VolumeVersion();
  }
  return true;
}

void SharedMarch::Follow(MarchedView& view)
{
  vtkMultiProcessStream order;
  this->Controller->Broadcast(order, 0);
  int kind = NothingToMarch;
  order >> kind;
  if (kind != March)
  {
    return;
  }
  bool volume = false;
  order >> volume;
  float* samples = nullptr;
  if (volume)
  {
    samples = ReadGrid(order, this->Volume); // null without room: said below, to the first rank
  }
  af::Mat34 P;
  MarchedView::Settings settings;
  Read(order, P, settings);
  vtkTypeInt64 values = 0;
  order >> values;
  double* bounds = nullptr;
  unsigned int segments = 0;
  order.Pop(bounds, segments);
  this->Segments.assign(bounds, bounds + segments);
  delete[] bounds;
  if (volume)
  {
    // Room for the volume on every rank, or the first rank marches this view alone.
    const int ready = samples ? 1 : 0;
    int all = 0;
    this->Controller->AllReduce(&ready, &all, 1, vtkCommunicator::MIN_OP);
    if (!all)
    {
      this->Volume->Initialize();
      return;
    }
    this->Controller->Broadcast(samples, this->Volume->GetNumberOfPoints(), 0);
    this->Volume->Modified();
  }
  // This rank's segment, or an empty one if its march did not come to Join (it sends one all
  // the same, as every rank must).
  this->Values = static_cast<vtkIdType>(values);
  this->Joined = false;
  this->Planned = false;
  settings.Share = this;
  settings.SpreadOntoPixels = false; // this rank's rays are joined, never drawn here
  const int components = af::CompositeComponents(settings.Composite.Mode);
  this->Components = components;
  try
  {
    // (ParaView's timer log shows it for each rank.)
    vtkTimerLogScope timer("Over Composite: march a depth segment for the first rank");
    view.Render(this->Volume, nullptr, P, settings);
  }
  catch (...)
  {
    // Said on the first rank, which then draws nothing; the collective below still takes place.
  }
  if (!this->Joined)
  {
    std::string ignored;
    this->Join(nullptr, components, 0.0, ignored);
  }
}

bool SharedMarch::Join(std::vector<float>* rays, int components, double samples, std::string& why)
{
  this->Joined = true;
  const vtkIdType n = this->Values;
  const bool marched = rays && this->Planned && static_cast<vtkIdType>(rays->size()) == n;
  const double mine[2] = { marched ? 1.0 : 0.0, samples };
  std::vector<double> states(this->Leads() ? 2 * this->Ranks : 0);
  this->Controller->Gather(mine, states.data(), 2, 0);
  // The segments joined in depth order by a tree: at step s, rank r (a multiple of 2s) joins
  // behind its own image the one rank r + s holds (ranks r + s .. r + 2s - 1, the segments just
  // behind), and rank r + s is done. The first rank receives log2 N images, none holds more
  // than two, and the joins spread over the ranks.
  std::vector<float>& joined = this->Joining;
  if (marched)
  {
    joined.swap(*rays);
  }
  else
  {
    joined.assign(n, 0.0f); // an empty segment: the first rank says which rank failed
  }
  const std::size_t pixels = static_cast<std::size_t>(n / components);
  for (int step = 1; step < this->Ranks; step *= 2)
  {
    if (this->Rank % (2 * step) != 0)
    {
      this->Controller->Send(joined.data(), n, this->Rank - step, SegmentTag);
      break;
    }
    if (this->Rank + step < this->Ranks)
    {
      this->Behind.resize(n);
      this->Controller->Receive(this->Behind.data(), n, this->Rank + step, SegmentTag);
      af::JoinBehind(joined.data(), this->Behind.data(), components, pixels);
    }
  }
  if (marched)
  {
    joined.swap(*rays); // the whole rays' image on the first rank
  }
  if (!this->Leads())
  {
    return true;
  }
  this->MarchedRanks = 0;
  this->MarchedSamples = 0.0;
  std::vector<double> samplesOf(this->Ranks);
  for (int r = 0; r < this->Ranks; ++r)
  {
    samplesOf[r] = states[2 * r + 1];
    if (states[2 * r] != 1.0)
    {
      std::ostringstream message;
      message << "rank " << r << " of " << this->Ranks
              << " could not march its depth segment of the rays (its own messages say why); "
                 "nothing is drawn";
      why = message.str();
      return false;
    }
    ++this->MarchedRanks;
    this->MarchedSamples += states[2 * r + 1];
  }
  // The next march's segments, towards equal samples.
  this->Segments = af::BalanceSegments(this->Segments, samplesOf);
  return true;
}
} // namespace afvtk
