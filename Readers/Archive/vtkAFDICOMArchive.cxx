#include "vtkAFDICOMArchive.h"

#include "afArchiveClient.h"
#include "vtkAFAngiogramReader.h"
#include "vtkAFCommon.h"
#include "vtkAFMedicalVolumeReader.h"

#include <vtkCallbackCommand.h>
#include <vtkCommand.h>
#include <vtkDataObject.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <vtksys/SystemTools.hxx>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>

vtkStandardNewMacro(vtkAFDICOMArchive);

namespace
{
const char* const NoSeries = "None";

/// Collects what an inner reader reports, so that its message reaches the user inside ours.
struct MessageCatcher
{
  std::string Errors, Warnings;
  vtkNew<vtkCallbackCommand> Callback;
  MessageCatcher()
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback(
      [](vtkObject*, unsigned long event, void* self, void* message)
      {
        auto* catcher = static_cast<MessageCatcher*>(self);
        std::string text = message ? static_cast<const char*>(message) : "";
        // VTK's message carries "ERROR: In file, line N\nclass (address): "; keep the text.
        const std::size_t colon = text.find("): ");
        if (colon != std::string::npos)
        {
          text = text.substr(colon + 3);
        }
        while (!text.empty() && (text.back() == '\n' || text.back() == ' '))
        {
          text.pop_back();
        }
        std::string& into = event == vtkCommand::ErrorEvent ? catcher->Errors : catcher->Warnings;
        into += (into.empty() ? "" : "; ") + text;
      });
  }
  void Watch(vtkObject* object)
  {
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
    object->AddObserver(vtkCommand::WarningEvent, this->Callback);
  }
};

bool IsProjectionModality(const std::string& modality)
{
  return modality == "XA" || modality == "RF" || modality == "CR" || modality == "DX";
}

std::string DefaultCacheFolder()
{
  const char* xdg = std::getenv("XDG_CACHE_HOME");
  const char* home = std::getenv("HOME");
  std::string base = xdg && *xdg ? xdg : (home && *home ? std::string(home) + "/.cache" : ".");
  return base + "/AngioFusion/archive";
}

std::string Megabytes(double bytes)
{
  char text[32];
  std::snprintf(text, sizeof text, "%.1f MB", bytes / 1e6);
  return text;
}
} // namespace

struct vtkAFDICOMArchive::Internals
{
  std::vector<af::ArchiveSeries> Patients, Studies, Series;
  std::string QueryKey;  ///< the query whose answers the lists hold; empty when none
  int QueriedRefresh = 0;
  vtkSmartPointer<vtkAlgorithm> Reader; ///< reads the chosen, cached series
  std::string ReaderKey;                ///< series folder and frame the reader was set up for
  std::string ReaderName;
  /// The image the reader made while it checked the staged series: the same files, now in the
  /// cache, so the first RequestData hands it over instead of reading them a second time.
  vtkSmartPointer<vtkImageData> Checked;
  std::string CheckedKey;
  std::string Error; ///< why RequestInformation failed, repeated by RequestData

  /// A reader for a series in folder, its information updated; null and error on failure.
  vtkSmartPointer<vtkAlgorithm> OpenReader(const std::string& folder,
                                           const std::vector<af::CachedInstance>& instances,
                                           const std::string& seriesUid,
                                           const std::string& modality, int frame,
                                           bool readVoxels, std::string& error,
                                           std::string& warnings)
  {
    vtkSmartPointer<vtkAlgorithm> reader;
    MessageCatcher catcher;
    if (IsProjectionModality(modality))
    {
      auto angiogram = vtkSmartPointer<vtkAFAngiogramReader>::New();
      angiogram->SetFileName((folder + "/" + instances.front().FileName).c_str());
      angiogram->SetFrame(frame);
      this->ReaderName = "Angiogram Reader";
      reader = angiogram;
    }
    else
    {
      auto volume = vtkSmartPointer<vtkAFMedicalVolumeReader>::New();
      volume->SetFileName(folder.c_str());
      volume->SetSeriesUID(seriesUid.c_str());
      this->ReaderName = "Medical Volume Reader";
      reader = volume;
    }
    catcher.Watch(reader);
    reader->UpdateInformation();
    if (catcher.Errors.empty() && readVoxels)
    {
      reader->Update();
      vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
      if (catcher.Errors.empty() && (!image || image->GetNumberOfPoints() == 0))
      {
        catcher.Errors = "it produced no image";
      }
    }
    warnings = catcher.Warnings;
    if (!catcher.Errors.empty())
    {
      error = catcher.Errors;
      return nullptr;
    }
    return reader;
  }
};

vtkAFDICOMArchive::vtkAFDICOMArchive()
  : Internal(new Internals)
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(0);
}

vtkAFDICOMArchive::~vtkAFDICOMArchive() = default;

void vtkAFDICOMArchive::SetSeriesInstanceUID(const char* uid)
{
  // A line of the GUI's list ("UID  CT #2 ...") selects by its first word, the UID.
  std::string value = uid ? uid : "";
  value = value.substr(0, value.find_first_of(" \t"));
  if (value == NoSeries)
  {
    value.clear();
  }
  if (value != this->SeriesInstanceUID)
  {
    this->SeriesInstanceUID = value;
    this->Modified();
  }
}

vtkStringArray* vtkAFDICOMArchive::GetSeriesUIDList()
{
  // "None" first, so that ParaView's list domain defaults to querying only.
  this->SeriesUIDArray->Initialize();
  this->SeriesUIDArray->InsertNextValue(NoSeries);
  for (const af::ArchiveSeries& s : this->Internal->Series)
  {
    this->SeriesUIDArray->InsertNextValue(s.SeriesInstanceUID);
  }
  return this->SeriesUIDArray;
}

vtkStringArray* vtkAFDICOMArchive::GetSeriesDescriptionList()
{
  this->SeriesDescriptionArray->Initialize();
  this->SeriesDescriptionArray->InsertNextValue("query only, retrieve nothing");
  for (const af::ArchiveSeries& s : this->Internal->Series)
  {
    this->SeriesDescriptionArray->InsertNextValue(af::DescribeSeries(s));
  }
  return this->SeriesDescriptionArray;
}

vtkStringArray* vtkAFDICOMArchive::GetSeriesChoiceList()
{
  this->SeriesChoiceArray->Initialize();
  this->SeriesChoiceArray->InsertNextValue(std::string(NoSeries) + "  (query only, retrieve nothing)");
  for (const af::ArchiveSeries& s : this->Internal->Series)
  {
    this->SeriesChoiceArray->InsertNextValue(s.SeriesInstanceUID + "  " + af::DescribeSeries(s));
  }
  return this->SeriesChoiceArray;
}

vtkStringArray* vtkAFDICOMArchive::GetStudyList()
{
  this->StudyArray->Initialize();
  for (const af::ArchiveSeries& s : this->Internal->Studies)
  {
    this->StudyArray->InsertNextValue(s.StudyInstanceUID + "  " + s.StudyDate + "  " +
                                      s.StudyDescription + "  " + s.PatientName + " [" +
                                      s.PatientID + "]" +
                                      (s.AccessionNumber.empty() ? "" : "  acc. " + s.AccessionNumber));
  }
  return this->StudyArray;
}

vtkStringArray* vtkAFDICOMArchive::GetPatientList()
{
  this->PatientArray->Initialize();
  for (const af::ArchiveSeries& s : this->Internal->Patients)
  {
    this->PatientArray->InsertNextValue(s.PatientID + "  " + s.PatientName +
                                        (s.PatientBirthDate.empty() ? "" : "  born " + s.PatientBirthDate));
  }
  return this->PatientArray;
}

int vtkAFDICOMArchive::RequestInformation(vtkInformation*, vtkInformationVector**,
                                          vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  vtkInformation* info = outputs->GetInformationObject(0);
  in.Error.clear();
  const int empty[6] = { 0, -1, 0, -1, 0, -1 };
  const auto announceNothing = [&]()
  {
    in.Reader = nullptr;
    in.ReaderKey.clear();
    this->CachedSeriesFolder.clear();
    if (vtkDataObject* output = vtkDataObject::GetData(outputs, 0))
    {
      output->Initialize();
    }
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
  };
  const auto fail = [&](const std::string& message)
  {
    vtkErrorMacro("DICOM Archive: " << message);
    in.Error = message;
    announceNothing();
    return 0;
  };

  // Read and check every property before anything goes on the wire.
  af::ArchiveEndpoint endpoint;
  endpoint.Transport = this->Transport == 1 ? af::ArchiveTransport::DicomWeb : af::ArchiveTransport::Dimse;
  endpoint.Host = this->Host;
  endpoint.Port = this->Port;
  endpoint.CalledAETitle = this->CalledAETitle;
  endpoint.CallingAETitle = this->CallingAETitle;
  endpoint.Url = this->DICOMwebURL;
  endpoint.TimeoutSeconds = this->Timeout;
  af::ArchiveQuery query;
  query.PatientID = this->PatientID;
  query.PatientName = this->PatientName;
  query.StudyDateFrom = this->StudyDateFrom;
  query.StudyDateTo = this->StudyDateTo;
  query.AccessionNumber = this->AccessionNumber;
  query.Modality = this->Modality;
  query.StudyInstanceUID = this->StudyInstanceUID;
  std::string error;
  // No server named yet (a source just made, in the GUI or pvpython): ask nothing now, and say
  // what is missing if data is asked for.
  if (endpoint.Transport == af::ArchiveTransport::Dimse ? this->Host.empty() : this->DICOMwebURL.empty())
  {
    announceNothing();
    in.Error = endpoint.Transport == af::ArchiveTransport::Dimse
      ? "no Host; set Host and DICOMPort to the DICOM server's (or choose the DICOMweb transport)"
      : "no DICOMwebURL; set it to the server's DICOMweb root (for Orthanc http://HOST:8042/dicom-web)";
    return 1;
  }
  if (endpoint.Transport == af::ArchiveTransport::Dimse)
  {
    if (this->Host.empty() || this->Host.find_first_of(" \t\r\n/") != std::string::npos)
    {
      return fail("Host '" + this->Host + "' is not a host name or address; set the DICOM "
                  "server's Host");
    }
    if (this->Port < 1 || this->Port > 65535)
    {
      return fail("DICOMPort " + std::to_string(this->Port) + " is outside 1 to 65535; set the "
                  "DICOM server's port (often 104 or 4242)");
    }
    if (!af::CheckAETitle(this->CalledAETitle, "CalledAETitle", error) ||
        !af::CheckAETitle(this->CallingAETitle, "CallingAETitle", error))
    {
      return fail(error);
    }
  }
  else if (this->DICOMwebURL.rfind("http://", 0) != 0 && this->DICOMwebURL.rfind("https://", 0) != 0)
  {
    return fail("DICOMwebURL '" + this->DICOMwebURL + "' is not an http:// or https:// URL; set "
                "it to the server's DICOMweb root (for Orthanc http://HOST:8042/dicom-web)");
  }
  if (!(this->Timeout > 0.0 && this->Timeout <= 3600.0))
  {
    return fail("Timeout " + std::to_string(this->Timeout) + " s is not within (0, 3600]; set "
                "the seconds to wait for the server");
  }
  if (!af::CheckArchiveQuery(query, error))
  {
    return fail(error);
  }
  if (!this->SeriesInstanceUID.empty() && !af::IsValidUid(this->SeriesInstanceUID))
  {
    return fail("SeriesInstanceUID '" + this->SeriesInstanceUID + "' is not a UID; choose one "
                "from the series list");
  }
  if (this->Frame < 0)
  {
    return fail("Frame " + std::to_string(this->Frame) + " is negative; frames count from 0");
  }
  const std::string cacheRoot = this->CacheFolder.empty() ? DefaultCacheFolder() : this->CacheFolder;

  // Ask the server: C-ECHO, then the patients, studies and series that match.
  std::ostringstream key;
  key << this->Transport << '|' << this->Host << '|' << this->Port << '|' << this->CalledAETitle
      << '|' << this->CallingAETitle << '|' << this->DICOMwebURL << '|' << query.PatientID << '|'
      << query.PatientName << '|' << query.StudyDateFrom << '|' << query.StudyDateTo << '|'
      << query.AccessionNumber << '|' << query.Modality << '|' << query.StudyInstanceUID;
  if (key.str() != in.QueryKey || this->Refresh != in.QueriedRefresh)
  {
    in.QueryKey.clear();
    in.Patients.clear();
    in.Studies.clear();
    in.Series.clear();
    this->ServerStatus.clear();
    std::string status;
    af::ArchiveResult echo = af::EchoArchive(endpoint, status);
    if (!echo.Ok)
    {
      return fail(echo.Error);
    }
    this->ServerStatus = status;
    af::ArchiveResult found =
      af::FindArchiveSeries(endpoint, query, in.Patients, in.Studies, in.Series);
    if (!found.Ok)
    {
      return fail(found.Error);
    }
    in.QueryKey = key.str();
    in.QueriedRefresh = this->Refresh;
  }
  if (in.Series.empty())
  {
    return fail("no series on the archive matches PatientID '" + query.PatientID +
                "', PatientName '" + query.PatientName + "', StudyDate '" + query.StudyDateFrom +
                "' to '" + query.StudyDateTo + "', AccessionNumber '" + query.AccessionNumber +
                "', Modality '" + query.Modality + "'" +
                (in.Studies.empty() ? std::string(" (no study matched)")
                                    : " (" + std::to_string(in.Studies.size()) +
                                        " studies matched, none with such a series)") +
                "; widen the query (\"*\" matches any run of characters, empty keys match all)");
  }
  if (this->SeriesInstanceUID.empty())
  {
    announceNothing();
    return 1;
  }
  const af::ArchiveSeries* chosen = nullptr;
  for (const af::ArchiveSeries& s : in.Series)
  {
    chosen = s.SeriesInstanceUID == this->SeriesInstanceUID ? &s : chosen;
  }
  if (!chosen)
  {
    return fail("series '" + this->SeriesInstanceUID + "' is not among the " +
                std::to_string(in.Series.size()) + " series this query found; choose one from "
                "the series list or widen the query");
  }

  // Retrieve the series once; only a series that the reader accepts enters the cache.
  af::CachedSeries cached;
  std::string warnings;
  if (!af::FindCachedSeries(cacheRoot, chosen->StudyInstanceUID, chosen->SeriesInstanceUID, cached))
  {
    af::SeriesStaging staging;
    if (!staging.Begin(cacheRoot, chosen->StudyInstanceUID, chosen->SeriesInstanceUID, error))
    {
      return fail(error);
    }
    this->SetAbortExecute(0);
    this->UpdateProgress(0.0);
    const auto progress = [this](int stored, int expected, std::uint64_t bytes)
    {
      const std::string text = "DICOM Archive: " + std::to_string(stored) +
                               (expected > 0 ? " of " + std::to_string(expected) : std::string()) +
                               " instances, " + Megabytes(static_cast<double>(bytes));
      this->SetProgressText(text.c_str());
      this->UpdateProgress(expected > 0 ? std::min(0.9, 0.9 * stored / expected)
                                        : 0.9 * stored / (stored + 1.0));
      return !this->GetAbortExecute();
    };
    const af::ArchiveResult got = af::RetrieveArchiveSeries(endpoint, *chosen, staging, progress);
    this->RetrievalSeconds = got.Seconds;
    this->RetrievedInstances = static_cast<int>(staging.Instances().size());
    this->RetrievedBytes = static_cast<double>(got.Bytes);
    this->SetProgressText(nullptr);
    if (got.Canceled)
    {
      vtkWarningMacro("DICOM Archive: retrieval of series '" << chosen->SeriesInstanceUID
                      << "' canceled after " << this->RetrievedInstances
                      << " instances; nothing was kept in the cache");
      in.Error = "retrieval canceled";
      announceNothing();
      return 1;
    }
    if (!got.Ok)
    {
      return fail(got.Error);
    }
    if (staging.Instances().empty())
    {
      return fail("the archive sent no instance of series '" + chosen->SeriesInstanceUID +
                  "'; check that CallingAETitle '" + this->CallingAETitle + "' may retrieve");
    }
    if (chosen->NumberOfInstances > 0 &&
        static_cast<int>(staging.Instances().size()) != chosen->NumberOfInstances)
    {
      return fail("the archive sent " + std::to_string(staging.Instances().size()) + " of the " +
                  std::to_string(chosen->NumberOfInstances) + " instances it listed for series '" +
                  chosen->SeriesInstanceUID + "'; nothing was kept; retrieve again");
    }
    // The modality the files state, not the one the query answered, picks the reader.
    std::string modality = chosen->Modality;
    std::vector<af::CachedInstance> staged = staging.Instances();
    std::stable_sort(staged.begin(), staged.end(),
                     [](const af::CachedInstance& a, const af::CachedInstance& b)
                     { return a.InstanceNumber < b.InstanceNumber; });
    vtkSmartPointer<vtkAlgorithm> checker = in.OpenReader(staging.Folder(), staged,
      chosen->SeriesInstanceUID, modality, this->Frame, true, error, warnings);
    if (!checker)
    {
      return fail("the retrieved series '" + chosen->SeriesInstanceUID + "' fails the " +
                  in.ReaderName + "'s checks: " + error + "; it was not kept in the cache");
    }
    if (!staging.Commit(modality, cached, error))
    {
      return fail(error);
    }
    in.Checked = vtkSmartPointer<vtkImageData>::New();
    in.Checked->ShallowCopy(checker->GetOutputDataObject(0));
    in.CheckedKey = cached.Folder + "|" + std::to_string(this->Frame);
    this->UpdateProgress(1.0);
  }
  else
  {
    this->RetrievalSeconds = 0.0;
    this->RetrievedInstances = 0;
    this->RetrievedBytes = 0.0;
  }

  // Read the cached series as the reader of its modality reads it from disk.
  const std::string readerKey = cached.Folder + "|" + std::to_string(this->Frame);
  if (!in.Reader || readerKey != in.ReaderKey)
  {
    in.Reader = in.OpenReader(cached.Folder, cached.Instances, cached.SeriesInstanceUID,
                              cached.Modality, this->Frame, false, error, warnings);
    if (!in.Reader)
    {
      return fail("the cached series in '" + cached.Folder + "' fails the " + in.ReaderName +
                  "'s checks: " + error + "; delete that folder to retrieve it again");
    }
    in.ReaderKey = readerKey;
  }
  if (!warnings.empty())
  {
    vtkWarningMacro("DICOM Archive: " << in.ReaderName << ": " << warnings);
  }
  this->CachedSeriesFolder = cached.Folder;
  vtkInformation* from = in.Reader->GetOutputInformation(0);
  info->Remove(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  info->Remove(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  info->CopyEntry(from, vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT());
  info->CopyEntry(from, vtkDataObject::ORIGIN());
  info->CopyEntry(from, vtkDataObject::SPACING());
  if (from->Has(vtkDataObject::DIRECTION()))
  {
    info->CopyEntry(from, vtkDataObject::DIRECTION());
  }
  else
  {
    info->Remove(vtkDataObject::DIRECTION());
  }
  return 1;
}

int vtkAFDICOMArchive::RequestData(vtkInformation*, vtkInformationVector**,
                                   vtkInformationVector* outputs)
{
  Internals& in = *this->Internal;
  vtkImageData* output = vtkImageData::GetData(outputs, 0);
  if (!output)
  {
    return 0;
  }
  if (!in.Reader)
  {
    output->Initialize();
    if (!in.Error.empty() && in.Error != "retrieval canceled")
    {
      vtkErrorMacro("DICOM Archive: " << in.Error);
      return 0;
    }
    return 1; // query only, or canceled: an empty image
  }
  if (in.Checked && in.CheckedKey == in.ReaderKey)
  {
    output->ShallowCopy(in.Checked);
    in.Checked = nullptr;
    return 1;
  }
  in.Checked = nullptr;
  MessageCatcher catcher;
  catcher.Watch(in.Reader);
  in.Reader->Update();
  if (!catcher.Errors.empty())
  {
    vtkErrorMacro("DICOM Archive: " << in.ReaderName << ": " << catcher.Errors);
    output->Initialize();
    return 0;
  }
  output->ShallowCopy(in.Reader->GetOutputDataObject(0));
  return 1;
}

void vtkAFDICOMArchive::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Transport: " << (this->Transport == 1 ? "DICOMweb" : "DIMSE") << "\n";
  os << indent << "Host: " << this->Host << ":" << this->Port << "\n";
  os << indent << "CalledAETitle: " << this->CalledAETitle << "\n";
  os << indent << "CallingAETitle: " << this->CallingAETitle << "\n";
  os << indent << "DICOMwebURL: " << this->DICOMwebURL << "\n";
  os << indent << "CacheFolder: " << this->CacheFolder << "\n";
  os << indent << "SeriesInstanceUID: " << this->SeriesInstanceUID << "\n";
  os << indent << "Timeout: " << this->Timeout << "\n";
}
