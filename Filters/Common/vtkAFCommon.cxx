#include "vtkAFCommon.h"

#include "afFieldNames.h"

#include <vtkAlgorithm.h>
#include <vtkDataObject.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkFieldData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPointSet.h>
#include <vtkSMPTools.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkStringArray.h>
#include <vtkTable.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace afvtk
{
vtkFloatArray* NewLargeFloatArray(vtkIdType count)
{
  constexpr std::size_t Huge = std::size_t(2) << 20;
  const std::size_t bytes = static_cast<std::size_t>(std::max<vtkIdType>(count, 1)) * sizeof(float);
  const std::size_t rounded = (bytes + Huge - 1) / Huge * Huge; // aligned_alloc wants a multiple
  void* memory = std::aligned_alloc(Huge, rounded);
  if (!memory)
  {
    return nullptr;
  }
#if defined(__linux__)
  madvise(memory, rounded, MADV_HUGEPAGE); // advice only: without it, ordinary pages
#endif
  vtkFloatArray* array = vtkFloatArray::New();
  array->SetArray(static_cast<float*>(memory), count, 0, vtkAbstractArray::VTK_DATA_ARRAY_FREE);
  return array;
}

void UseThreadedBackend()
{
  static std::once_flag once;
  std::call_once(once,
                 []
                 {
                   if (!std::getenv("VTK_SMP_BACKEND_IN_USE"))
                   {
                     vtkSMPTools::SetBackend("STDThread");
                   }
                 });
}

namespace
{
// Runs when the library is loaded (by the plugin, pvpython or a test), before any filter runs.
struct SelectBackendOnLoad
{
  SelectBackendOnLoad() { UseThreadedBackend(); }
} selectBackendOnLoad;
} // namespace

void ParallelFor(vtkIdType begin, vtkIdType end, vtkIdType grain,
                 const std::function<void(vtkIdType, vtkIdType)>& work)
{
  std::exception_ptr first;
  std::atomic<bool> failed{ false };
  std::mutex guard;
  const auto chunk = [&](vtkIdType b, vtkIdType e)
  {
    if (failed.load(std::memory_order_relaxed))
    {
      return; // an earlier chunk failed: what is left would be thrown away
    }
    try
    {
      work(b, e);
    }
    catch (...)
    {
      const std::lock_guard<std::mutex> lock(guard);
      if (!first)
      {
        first = std::current_exception();
      }
      failed = true;
    }
  };
  if (grain > 0)
  {
    vtkSMPTools::For(begin, end, grain, chunk);
  }
  else
  {
    vtkSMPTools::For(begin, end, chunk);
  }
  if (first)
  {
    std::rethrow_exception(first);
  }
}

bool ParallelForWithProgress(vtkAlgorithm* algorithm, vtkIdType count, double progressStart,
                             double progressEnd,
                             const std::function<void(vtkIdType, vtkIdType)>& work)
{
  // About 20 chunks for smooth progress; each a multiple of the thread count with at least four
  // items per thread, so that uneven items still balance across the threads within a chunk.
  const vtkIdType threads = std::max(1, vtkSMPTools::GetEstimatedNumberOfThreads());
  const vtkIdType perThread = std::max<vtkIdType>(4, (count + 20 * threads - 1) / (20 * threads));
  const vtkIdType chunk = perThread * threads;
  for (vtkIdType begin = 0; begin < count; begin += chunk)
  {
    const vtkIdType end = std::min(count, begin + chunk);
    ParallelFor(begin, end, 1, work);
    if (algorithm)
    {
      algorithm->UpdateProgress(progressStart +
                                (progressEnd - progressStart) * static_cast<double>(end) / count);
      if (algorithm->GetAbortExecute())
      {
        return false;
      }
    }
  }
  return true;
}

void AnnounceVolume(vtkInformation* info, const int dims[3], const af::Vec3& origin,
                    const af::Vec3& spacing, const af::Mat3& direction)
{
  const int extent[6] = { 0, dims[0] - 1, 0, dims[1] - 1, 0, dims[2] - 1 };
  info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  info->Set(vtkDataObject::SPACING(), spacing.data(), 3);
  info->Set(vtkDataObject::ORIGIN(), origin.data(), 3);
  double d[9];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 3; ++c)
    {
      d[3 * r + c] = direction(r, c);
    }
  }
  info->Set(vtkDataObject::DIRECTION(), d, 9);
  vtkDataObject::SetPointDataActiveScalarInfo(info, VTK_FLOAT, 1);
}

void AnnounceNothing(vtkInformationVector* outputs)
{
  if (vtkDataObject* output = vtkDataObject::GetData(outputs, 0))
  {
    output->Initialize();
  }
  const int empty[6] = { 0, -1, 0, -1, 0, -1 };
  outputs->GetInformationObject(0)->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
}

void RequestWholeInput(vtkInformationVector** inputs)
{
  vtkInformation* in = inputs[0]->GetInformationObject(0);
  in->Set(vtkStreamingDemandDrivenPipeline::UPDATE_EXTENT(),
          in->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()), 6);
}

void AddValues(vtkFieldData* fd, const char* name, const double* values, int count)
{
  vtkNew<vtkDoubleArray> array;
  array->SetName(name);
  array->SetNumberOfComponents(count);
  array->SetNumberOfTuples(1);
  for (int i = 0; i < count; ++i)
  {
    array->SetComponent(0, i, values[i]);
  }
  fd->AddArray(array);
}

void AddMatrix(vtkFieldData* fd, const char* name, const af::Mat4& m)
{
  double values[16];
  for (int r = 0; r < 4; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      values[4 * r + c] = m(r, c);
    }
  }
  AddValues(fd, name, values, 16);
}

void AddMatrix(vtkFieldData* fd, const char* name, const af::Mat34& m)
{
  double values[12];
  for (int r = 0; r < 3; ++r)
  {
    for (int c = 0; c < 4; ++c)
    {
      values[4 * r + c] = m(r, c);
    }
  }
  AddValues(fd, name, values, 12);
}

void AddString(vtkFieldData* fd, const char* name, const std::string& value)
{
  vtkNew<vtkStringArray> array;
  array->SetName(name);
  array->InsertNextValue(value);
  fd->AddArray(array);
}

std::vector<double> FieldValues(vtkDataObject* data, const char* name)
{
  std::vector<double> values;
  vtkDataArray* a = data ? data->GetFieldData()->GetArray(name) : nullptr;
  if (a && a->GetNumberOfTuples() > 0)
  {
    for (int c = 0; c < a->GetNumberOfComponents(); ++c)
    {
      values.push_back(a->GetComponent(0, c));
    }
  }
  return values;
}

std::string ReadProjectionMatrix(vtkDataObject* data, af::Mat34& P)
{
  vtkDataArray* matrix = nullptr;
  if (auto* table = vtkTable::SafeDownCast(data))
  {
    matrix = vtkArrayDownCast<vtkDataArray>(table->GetColumnByName(af::field::ProjectionMatrix));
  }
  if (!matrix && data)
  {
    matrix = data->GetFieldData()->GetArray(af::field::ProjectionMatrix);
  }
  const int components = matrix ? matrix->GetNumberOfComponents() : 0;
  if (!matrix || (components != 12 && components * matrix->GetNumberOfTuples() != 12))
  {
    return "has no \"ProjectionMatrix\" of 12 values (3x4, row-major): connect an Angiogram "
           "Camera output or data whose field data carries the camera";
  }
  for (int i = 0; i < 12; ++i)
  {
    P(i / 4, i % 4) = matrix->GetComponent(i / components, i % components);
  }
  af::Mat34 check = P; // checked only: a mirrored image's P keeps its sign
  if (!af::NormalizeProjection(check))
  {
    return "has a ProjectionMatrix that is not finite or whose left 3x3 block is singular: "
           "calibrate that view again";
  }
  return "";
}

std::string ReadLabelledPoints(vtkPointSet* set, const std::string& which,
                               std::map<std::string, af::Vec3>& points)
{
  if (!set || set->GetNumberOfPoints() == 0)
  {
    return "the " + which + " points are missing; connect a point set with a \"Label\" array";
  }
  auto* labels = vtkStringArray::SafeDownCast(set->GetPointData()->GetAbstractArray("Label"));
  if (!labels || labels->GetNumberOfValues() != set->GetNumberOfPoints())
  {
    return "the " + which + " points have no \"Label\" string array in their point data; label "
      "each point so the two sets can be paired";
  }
  for (vtkIdType i = 0; i < set->GetNumberOfPoints(); ++i)
  {
    double p[3];
    set->GetPoint(i, p);
    if (!points.emplace(labels->GetValue(i), af::Vec3(p)).second)
    {
      return "the " + which + " points use the label '" + labels->GetValue(i) + "' twice";
    }
  }
  return "";
}

std::string Sentence(const char* label, const std::string& problem)
{
  std::string sentence = std::string(label) + ": " + problem;
  const char last = problem.empty() ? ' ' : problem.back();
  if (last != '.' && last != '!' && last != '?')
  {
    sentence += '.';
  }
  return sentence;
}
std::string LabelOfClass(const char* className)
{
  std::string name = className ? className : "";
  if (name.rfind("vtkAF", 0) == 0)
  {
    name = name.substr(5);
  }
  std::string label;
  for (std::size_t i = 0; i < name.size(); ++i)
  {
    const bool upper = std::isupper(static_cast<unsigned char>(name[i])) != 0;
    const bool afterLower = i > 0 && std::islower(static_cast<unsigned char>(name[i - 1])) != 0;
    const bool endsAcronym = i > 0 && std::isupper(static_cast<unsigned char>(name[i - 1])) &&
      i + 1 < name.size() && std::islower(static_cast<unsigned char>(name[i + 1]));
    if (upper && (afterLower || endsAcronym))
    {
      label += ' ';
    }
    label += name[i];
  }
  return label;
}

std::string ProblemOfCurrentException()
{
  try
  {
    throw;
  }
  catch (const std::bad_alloc&)
  {
    return "there is not enough memory for this request (an allocation failed); reduce the "
           "output's size (a coarser spacing, a smaller region, fewer pixels or slices) or "
           "check that the input's header declares the size it holds";
  }
  catch (const std::exception& e)
  {
    return std::string("the request failed: ") + e.what() +
      "; check the inputs and settings, nothing was produced";
  }
  catch (...)
  {
    return "the request failed with an unknown exception; check the inputs and settings, nothing "
           "was produced";
  }
}

vtkTypeBool GuardRequest(vtkAlgorithm* algorithm, vtkInformationVector* outputs,
                         const std::function<vtkTypeBool()>& request)
{
  std::string problem;
  try
  {
    return request();
  }
  catch (...)
  {
    problem = ProblemOfCurrentException();
  }
  const std::string label = LabelOfClass(algorithm->GetClassName());
  vtkErrorWithObjectMacro(algorithm, << Sentence(label.c_str(), problem));
  // What a failed request leaves behind must not look like a result.
  for (int i = 0; outputs && i < outputs->GetNumberOfInformationObjects(); ++i)
  {
    if (vtkDataObject* output = vtkDataObject::GetData(outputs, i))
    {
      output->Initialize();
    }
  }
  return 0;
}
} // namespace afvtk
