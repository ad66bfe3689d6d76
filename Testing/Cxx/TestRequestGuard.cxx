// No exception leaves an AngioFusion algorithm: an allocation that fails (std::bad_alloc) or any
// other std::exception inside a request becomes an error naming the algorithm and empty outputs,
// for the classes that derive from vtkAFAlgorithm and for those on VTK's typed bases (an image
// filter, a reader).
#include "vtkAFAlgorithm.h"
#include "vtkAFCommon.h"
#include "vtkAFFiducialReader.h"
#include "vtkAFIsotropicResample.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDemandDrivenPipeline.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <gtest/gtest.h>

#include <chrono>
#include <mutex>
#include <new>
#include <set>
#include <stdexcept>
#include <string>
#include <thread>

namespace
{
enum class Failure
{
  None,
  Memory,
  Other
};

void Throw(Failure failure)
{
  if (failure == Failure::Memory)
  {
    throw std::bad_alloc();
  }
  if (failure == Failure::Other)
  {
    throw std::runtime_error("a table index out of range");
  }
}

// A point source that makes its points, then fails as a large allocation would: on the calling
// thread, or in one item of a parallel loop (on whichever thread runs it).
class ThrowingSource : public vtkAFAlgorithm
{
public:
  static ThrowingSource* New() { VTK_STANDARD_NEW_BODY(ThrowingSource); }
  vtkTypeMacro(ThrowingSource, vtkAFAlgorithm);
  Failure When = Failure::Memory;
  vtkIdType FailingItem = -1; ///< >= 0: fail in this item of a 4096-item afvtk::ParallelFor
  bool WithProgress = false;  ///< run that loop as afvtk::ParallelForWithProgress
  std::set<std::thread::id> Threads;

protected:
  ThrowingSource()
  {
    this->SetNumberOfInputPorts(0);
    this->SetNumberOfOutputPorts(1);
  }
  int FillOutputPortInformation(int, vtkInformation* info) override
  {
    info->Set(vtkDataObject::DATA_TYPE_NAME(), "vtkPolyData");
    return 1;
  }
  int RequestDataObject(vtkInformationVector* outputs)
  {
    vtkInformation* info = outputs->GetInformationObject(0);
    if (!vtkPolyData::SafeDownCast(info->Get(vtkDataObject::DATA_OBJECT())))
    {
      vtkNew<vtkPolyData> output;
      info->Set(vtkDataObject::DATA_OBJECT(), output);
    }
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputs) override
  {
    vtkPolyData* output = vtkPolyData::GetData(outputs, 0);
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(1, 2, 3);
    output->SetPoints(points);
    if (this->FailingItem < 0)
    {
      Throw(this->When);
      return 1;
    }
    std::mutex guard;
    const auto work = [&](vtkIdType begin, vtkIdType end)
    {
      {
        const std::lock_guard<std::mutex> lock(guard);
        this->Threads.insert(std::this_thread::get_id());
      }
      std::this_thread::sleep_for(std::chrono::microseconds(20)); // let every thread take items
      if (begin <= this->FailingItem && this->FailingItem < end)
      {
        Throw(this->When);
      }
    };
    if (this->WithProgress)
    {
      afvtk::ParallelForWithProgress(this, 4096, 0.0, 1.0, work);
    }
    else
    {
      afvtk::ParallelFor(0, 4096, 1, work);
    }
    return 1;
  }

public:
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override
  {
    if (request->Has(vtkDemandDrivenPipeline::REQUEST_DATA_OBJECT()))
    {
      return this->RequestDataObject(outputs);
    }
    return this->Superclass::ProcessRequest(request, inputs, outputs);
  }
};

// Isotropic Resample (a vtkImageAlgorithm) failing inside its RequestData.
class ThrowingResample : public vtkAFIsotropicResample
{
public:
  static ThrowingResample* New() { VTK_STANDARD_NEW_BODY(ThrowingResample); }
  vtkTypeMacro(ThrowingResample, vtkAFIsotropicResample);
  Failure When = Failure::Memory;

protected:
  int RequestData(vtkInformation* request, vtkInformationVector** inputs,
                  vtkInformationVector* outputs) override
  {
    const int ok = this->Superclass::RequestData(request, inputs, outputs);
    Throw(this->When);
    return ok;
  }
};

// The Fiducial Reader (a vtkPolyDataAlgorithm with no input) failing inside its RequestData.
class ThrowingFiducialReader : public vtkAFFiducialReader
{
public:
  static ThrowingFiducialReader* New() { VTK_STANDARD_NEW_BODY(ThrowingFiducialReader); }
  vtkTypeMacro(ThrowingFiducialReader, vtkAFFiducialReader);

protected:
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* outputs) override
  {
    vtkPolyData* output = vtkPolyData::GetData(outputs, 0);
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(1, 2, 3);
    output->SetPoints(points);
    throw std::bad_alloc();
  }
};

/// The errors an algorithm reports, caught as ParaView's output window would show them.
struct Errors
{
  std::string Text;
  vtkNew<vtkCallbackCommand> Callback;
  explicit Errors(vtkObject* object)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback(
      [](vtkObject*, unsigned long, void* self, void* message)
      { static_cast<Errors*>(self)->Text += static_cast<const char*>(message); });
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
  }
};

vtkSmartPointer<vtkImageData> SmallVolume()
{
  auto image = vtkSmartPointer<vtkImageData>::New();
  image->SetDimensions(6, 5, 4);
  image->SetSpacing(1.0, 1.0, 2.0);
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(image->GetScalarPointer());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    values[i] = static_cast<float>(i);
  }
  return image;
}
} // namespace

TEST(RequestGuard, AFailedAllocationInAnAlgorithmIsAnErrorAndAnEmptyOutput)
{
  for (const Failure failure : { Failure::Memory, Failure::Other })
  {
    vtkNew<ThrowingSource> source;
    source->When = failure;
    Errors errors(source);
    source->Update();
    vtkPolyData* output = vtkPolyData::SafeDownCast(source->GetOutputDataObject(0));
    ASSERT_NE(output, nullptr);
    EXPECT_EQ(output->GetNumberOfPoints(), 0) << "a failed request leaves no partial output";
    EXPECT_NE(errors.Text.find("Throwing Source: "), std::string::npos) << errors.Text;
    EXPECT_NE(errors.Text.find(failure == Failure::Memory ? "not enough memory"
                                                          : "a table index out of range"),
              std::string::npos)
      << errors.Text;
  }
  // Without a failure the same source makes its point.
  vtkNew<ThrowingSource> fine;
  fine->When = Failure::None;
  fine->Update();
  EXPECT_EQ(vtkPolyData::SafeDownCast(fine->GetOutputDataObject(0))->GetNumberOfPoints(), 1);
}

TEST(RequestGuard, AnExceptionInAnyThreadOfAParallelLoopIsAnErrorNotAnEndOfTheProcess)
{
  // vtkSMPTools ends the process for an exception thrown in one of its worker threads; the
  // project's loops hand it to the calling thread, where the guard reports it.
  for (const bool withProgress : { false, true })
  {
    for (const vtkIdType item : { vtkIdType(0), vtkIdType(2049), vtkIdType(4095) })
    {
      vtkNew<ThrowingSource> source;
      source->FailingItem = item;
      source->WithProgress = withProgress;
      Errors errors(source);
      source->Update();
      EXPECT_EQ(vtkPolyData::SafeDownCast(source->GetOutputDataObject(0))->GetNumberOfPoints(), 0);
      EXPECT_NE(errors.Text.find("not enough memory"), std::string::npos) << errors.Text;
      if (std::thread::hardware_concurrency() > 1 && item == 4095)
      {
        EXPECT_GT(source->Threads.size(), 1u) << "the loop ran on worker threads";
      }
    }
  }
  // Without a failure the loop runs every item and the source makes its point.
  vtkNew<ThrowingSource> fine;
  fine->When = Failure::None;
  fine->FailingItem = 7;
  fine->Update();
  EXPECT_EQ(vtkPolyData::SafeDownCast(fine->GetOutputDataObject(0))->GetNumberOfPoints(), 1);
}

TEST(RequestGuard, ImageFiltersAndReadersOnVtkBasesAreGuardedToo)
{
  vtkNew<ThrowingResample> resample;
  resample->SetInputData(SmallVolume());
  {
    Errors errors(resample);
    resample->Update();
    EXPECT_EQ(resample->GetOutput()->GetNumberOfPoints(), 0);
    EXPECT_NE(errors.Text.find("not enough memory"), std::string::npos) << errors.Text;
  }
  resample->When = Failure::None;
  resample->Modified();
  resample->Update();
  EXPECT_GT(resample->GetOutput()->GetNumberOfPoints(), 0) << "the filter still works";

  vtkNew<ThrowingFiducialReader> reader;
  Errors errors(reader);
  reader->Update();
  EXPECT_EQ(reader->GetOutput()->GetNumberOfPoints(), 0);
  EXPECT_NE(errors.Text.find("Throwing Fiducial Reader: there is not enough memory"),
            std::string::npos)
    << errors.Text;
}

TEST(RequestGuard, LabelsComeFromClassNamesAsTheGuiShowsThem)
{
  EXPECT_EQ(afvtk::LabelOfClass("vtkAFOverProjection"), "Over Projection");
  EXPECT_EQ(afvtk::LabelOfClass("vtkAFDICOMArchive"), "DICOM Archive");
  EXPECT_EQ(afvtk::LabelOfClass("vtkAFRenderingPSF"), "Rendering PSF");
  EXPECT_EQ(afvtk::LabelOfClass("vtkAFMedicalVolumeReader"), "Medical Volume Reader");
}
