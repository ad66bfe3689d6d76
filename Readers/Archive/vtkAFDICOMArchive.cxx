#include "vtkAFDICOMArchive.h"

#include "afArchiveClient.h"
#include "vtkAFAngiogramReader.h"
#include "vtkAFCommon.h"
#include "vtkAFMedicalVolumeReader.h"
#include "vtkAFPieces.h"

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

vtkAFProcessRequestMacro(vtkAFDICOMArchive);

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

/// The properties as the network side takes them, checked.
struct Settings
{
  af::ArchiveEndpoint Endpoint;
  af::ArchiveQuery Query;
  std::string CacheRoot;
  bool ServerNamed = false; ///< false: no Host (DIMSE) or URL (DICOMweb) yet
};
} // namespace

struct vtkAFDICOMArchive::Internals
{
  enum class Outcome
  {
    Done,
    Canceled,
    Failed
  };

  std::vector<af::ArchiveSeries> Patients, Studies, Series;
  std::string QueryKey; ///< the query whose answers the lists hold; empty when none
  int QueriedRefresh = 0;
  vtkSmartPointer<vtkAlgorithm> Reader; ///< reads the chosen, cached series
  std::string ReaderKey;                ///< series folder and frame the reader was set up for
  std::string ReaderName;
  /// The image the reader made while it checked the staged series: the same files, now in the
  /// cache, so the first RequestData hands it over instead of reading them a second time.
  vtkSmartPointer<vtkImageData> Checked;
  std::string CheckedKey;
  std::string Error; ///< why RequestInformation failed, repeated by RequestData

  /// Every property checked; the first problem in error. A server not yet named is not an
  /// error here (ServerNamed false, error says what to set).
  bool ReadSettings(vtkAFDICOMArchive* self, Settings& s, std::string& error)
  {
    af::ArchiveEndpoint& e = s.Endpoint;
    const bool dimse = self->Transport != 1;
    e.Transport = dimse ? af::ArchiveTransport::Dimse : af::ArchiveTransport::DicomWeb;
    e.Host = self->Host;
    e.Port = self->Port;
    e.CalledAETitle = self->CalledAETitle;
    e.CallingAETitle = self->CallingAETitle;
    e.Url = self->DICOMwebURL;
    e.TimeoutSeconds = self->Timeout;
    af::ArchiveQuery& q = s.Query;
    q.PatientID = self->PatientID;
    q.PatientName = self->PatientName;
    q.StudyDateFrom = self->StudyDateFrom;
    q.StudyDateTo = self->StudyDateTo;
    q.AccessionNumber = self->AccessionNumber;
    q.Modality = self->Modality;
    q.StudyInstanceUID = self->StudyInstanceUID;
    s.CacheRoot = self->CacheFolder.empty() ? DefaultCacheFolder() : self->CacheFolder;
    s.ServerNamed = dimse ? !e.Host.empty() : !e.Url.empty();
    if (!s.ServerNamed)
    {
      error = dimse ? "no Host; set Host and DICOMPort to the DICOM server's (or choose the "
                      "DICOMweb transport)"
                    : "no DICOMwebURL; set it to the server's DICOMweb root (for Orthanc "
                      "http://HOST:8042/dicom-web)";
      return true;
    }
    if (dimse && e.Host.find_first_of(" \t\r\n/") != std::string::npos)
    {
      error = "Host '" + e.Host + "' is not a host name or address; set the DICOM server's Host";
      return false;
    }
    if (dimse && (e.Port < 1 || e.Port > 65535))
    {
      error = "DICOMPort " + std::to_string(e.Port) +
        " is outside 1 to 65535; set the DICOM "
        "server's port (often 104 or 4242)";
      return false;
    }
    if (dimse &&
        (!af::CheckAETitle(e.CalledAETitle, "CalledAETitle", error) ||
         !af::CheckAETitle(e.CallingAETitle, "CallingAETitle", error)))
    {
      return false;
    }
    if (!dimse && e.Url.rfind("http://", 0) != 0 && e.Url.rfind("https://", 0) != 0)
    {
      error = "DICOMwebURL '" + e.Url +
        "' is not an http:// or https:// URL; set it to the "
        "server's DICOMweb root (for Orthanc http://HOST:8042/dicom-web)";
      return false;
    }
    if (!(e.TimeoutSeconds > 0.0 && e.TimeoutSeconds <= 3600.0))
    {
      error = "Timeout " + std::to_string(e.TimeoutSeconds) +
        " s is not within (0, 3600]; set "
        "the seconds to wait for the server";
      return false;
    }
    if (!af::CheckArchiveQuery(q, error))
    {
      return false;
    }
    if (!self->SeriesInstanceUID.empty() && !af::IsValidUid(self->SeriesInstanceUID))
    {
      error = "SeriesInstanceUID '" + self->SeriesInstanceUID +
        "' is not a UID; choose one "
        "from the series list";
      return false;
    }
    if (self->Frame < 0)
    {
      error = "Frame " + std::to_string(self->Frame) + " is negative; frames count from 0";
      return false;
    }
    return true;
  }

  /// C-ECHO, then the patients, studies and series that match (unless this very question, to
  /// this very server, was answered already and Refresh did not change).
  bool Search(vtkAFDICOMArchive* self, const Settings& s, std::string& error)
  {
    const af::ArchiveQuery& q = s.Query;
    std::ostringstream key;
    key << self->Transport << '|' << self->Host << '|' << self->Port << '|' << self->CalledAETitle
        << '|' << self->CallingAETitle << '|' << self->DICOMwebURL << '|' << q.PatientID << '|'
        << q.PatientName << '|' << q.StudyDateFrom << '|' << q.StudyDateTo << '|'
        << q.AccessionNumber << '|' << q.Modality << '|' << q.StudyInstanceUID;
    if (key.str() != this->QueryKey || self->Refresh != this->QueriedRefresh)
    {
      this->QueryKey.clear();
      this->Patients.clear();
      this->Studies.clear();
      this->Series.clear();
      self->ServerStatus.clear();
      std::string status;
      const af::ArchiveResult echo = af::EchoArchive(s.Endpoint, status);
      if (!echo.Ok)
      {
        error = echo.Error;
        return false;
      }
      self->ServerStatus = status;
      const af::ArchiveResult found =
        af::FindArchiveSeries(s.Endpoint, q, this->Patients, this->Studies, this->Series);
      if (!found.Ok)
      {
        error = found.Error;
        return false;
      }
      this->QueryKey = key.str();
      this->QueriedRefresh = self->Refresh;
    }
    if (this->Series.empty())
    {
      error = "no series on the archive matches PatientID '" + q.PatientID + "', PatientName '" +
        q.PatientName + "', StudyDate '" + q.StudyDateFrom + "' to '" + q.StudyDateTo +
        "', AccessionNumber '" + q.AccessionNumber + "', Modality '" + q.Modality + "'" +
        (this->Studies.empty() ? std::string(" (no study matched)")
                               : " (" + std::to_string(this->Studies.size()) +
             " studies matched, none with such a series)") +
        "; widen the query (\"*\" matches any run of characters, empty keys match all)";
      return false;
    }
    return true;
  }

  /// The listed series that SeriesInstanceUID names.
  const af::ArchiveSeries* Choose(vtkAFDICOMArchive* self, std::string& error) const
  {
    for (const af::ArchiveSeries& s : this->Series)
    {
      if (s.SeriesInstanceUID == self->SeriesInstanceUID)
      {
        return &s;
      }
    }
    error = "series '" + self->SeriesInstanceUID + "' is not among the " +
      std::to_string(this->Series.size()) +
      " series this query found; choose one from "
      "the series list or widen the query";
    return nullptr;
  }

  /// The chosen series complete in the cache: found there, or retrieved into a staging folder,
  /// read there by its reader, and committed.
  Outcome Retrieve(vtkAFDICOMArchive* self, const Settings& s, const af::ArchiveSeries& chosen,
                   af::CachedSeries& cached, std::string& error)
  {
    self->RetrievalSeconds = 0.0;
    self->RetrievedInstances = 0;
    self->RetrievedBytes = 0.0;
    if (af::FindCachedSeries(s.CacheRoot, chosen.StudyInstanceUID, chosen.SeriesInstanceUID,
                             cached))
    {
      return Outcome::Done;
    }
    af::SeriesStaging staging;
    if (!staging.Begin(s.CacheRoot, chosen.StudyInstanceUID, chosen.SeriesInstanceUID, error))
    {
      return Outcome::Failed;
    }
    self->SetAbortExecute(0);
    self->UpdateProgress(0.0);
    const auto progress = [self](int stored, int expected, std::uint64_t bytes)
    {
      const std::string text = "DICOM Archive: " + std::to_string(stored) +
        (expected > 0 ? " of " + std::to_string(expected) : std::string()) + " instances, " +
        Megabytes(static_cast<double>(bytes));
      self->SetProgressText(text.c_str());
      self->UpdateProgress(expected > 0 ? std::min(0.9, 0.9 * stored / expected)
                                        : 0.9 * stored / (stored + 1.0));
      return !self->GetAbortExecute();
    };
    const af::ArchiveResult got = af::RetrieveArchiveSeries(s.Endpoint, chosen, staging, progress);
    const int count = static_cast<int>(staging.Instances().size());
    self->RetrievalSeconds = got.Seconds;
    self->RetrievedInstances = count;
    self->RetrievedBytes = static_cast<double>(got.Bytes);
    self->SetProgressText(nullptr);
    if (got.Canceled)
    {
      error = "retrieval of series '" + chosen.SeriesInstanceUID + "' canceled after " +
        std::to_string(count) + " instances; nothing was kept in the cache";
      return Outcome::Canceled;
    }
    if (!got.Ok)
    {
      error = got.Error;
      return Outcome::Failed;
    }
    if (count == 0)
    {
      error = "the archive sent no instance of series '" + chosen.SeriesInstanceUID +
        "'; check that CallingAETitle '" + s.Endpoint.CallingAETitle + "' may retrieve";
      return Outcome::Failed;
    }
    if (chosen.NumberOfInstances > 0 && count != chosen.NumberOfInstances)
    {
      error = "the archive sent " + std::to_string(count) + " of the " +
        std::to_string(chosen.NumberOfInstances) + " instances it listed for series '" +
        chosen.SeriesInstanceUID + "'; nothing was kept; retrieve again";
      return Outcome::Failed;
    }
    // The modality the files state, not the one the search answered, picks the reader.
    const std::string modality = got.Modality.empty() ? chosen.Modality : got.Modality;
    std::vector<af::CachedInstance> staged = staging.Instances();
    std::stable_sort(staged.begin(), staged.end(),
                     [](const af::CachedInstance& a, const af::CachedInstance& b)
                     { return a.InstanceNumber < b.InstanceNumber; });
    std::string warnings;
    vtkSmartPointer<vtkAlgorithm> checker =
      this->OpenReader(staging.Folder(), staged, chosen.SeriesInstanceUID, modality, self->Frame,
                       true, error, warnings);
    if (!checker)
    {
      error = "the retrieved series '" + chosen.SeriesInstanceUID + "' fails the " +
        this->ReaderName + "'s checks: " + error + "; it was not kept in the cache";
      return Outcome::Failed;
    }
    if (!staging.Commit(modality, cached, error))
    {
      return Outcome::Failed;
    }
    this->Checked = vtkSmartPointer<vtkImageData>::New();
    this->Checked->ShallowCopy(checker->GetOutputDataObject(0));
    this->CheckedKey = cached.Folder + "|" + std::to_string(self->Frame);
    self->UpdateProgress(1.0);
    return Outcome::Done;
  }

  /// The reader of the cached series, its information updated (kept while folder and frame stay).
  bool OpenCached(vtkAFDICOMArchive* self, const af::CachedSeries& cached, std::string& error)
  {
    const std::string key = cached.Folder + "|" + std::to_string(self->Frame);
    std::string warnings;
    if (!this->Reader || key != this->ReaderKey)
    {
      this->Reader = this->OpenReader(cached.Folder, cached.Instances, cached.SeriesInstanceUID,
                                      cached.Modality, self->Frame, false, error, warnings);
      if (!this->Reader)
      {
        error = "the cached series in '" + cached.Folder + "' fails the " + this->ReaderName +
          "'s checks: " + error + "; delete that folder to retrieve it again";
        return false;
      }
      this->ReaderKey = key;
    }
    if (!warnings.empty())
    {
      vtkWarningWithObjectMacro(self, "DICOM Archive: " << this->ReaderName << ": " << warnings);
    }
    return true;
  }

  /// A reader for a series in folder, its information updated; null and error on failure.
  vtkSmartPointer<vtkAlgorithm> OpenReader(const std::string& folder,
                                           const std::vector<af::CachedInstance>& instances,
                                           const std::string& seriesUid,
                                           const std::string& modality, int frame, bool readVoxels,
                                           std::string& error, std::string& warnings)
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
  this->SeriesChoiceArray->InsertNextValue(std::string(NoSeries) +
                                           "  (query only, retrieve nothing)");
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
    this->StudyArray->InsertNextValue(
      s.StudyInstanceUID + "  " + s.StudyDate + "  " + s.StudyDescription + "  " + s.PatientName +
      " [" + s.PatientID + "]" + (s.AccessionNumber.empty() ? "" : "  acc. " + s.AccessionNumber));
  }
  return this->StudyArray;
}

vtkStringArray* vtkAFDICOMArchive::GetPatientList()
{
  this->PatientArray->Initialize();
  for (const af::ArchiveSeries& s : this->Internal->Patients)
  {
    this->PatientArray->InsertNextValue(
      s.PatientID + "  " + s.PatientName +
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
  const auto announceNothing = [&]()
  {
    in.Reader = nullptr;
    in.ReaderKey.clear();
    this->CachedSeriesFolder.clear();
    if (vtkDataObject* output = vtkDataObject::GetData(outputs, 0))
    {
      output->Initialize();
    }
    const int empty[6] = { 0, -1, 0, -1, 0, -1 };
    info->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), empty, 6);
  };
  const auto fail = [&](const std::string& message)
  {
    vtkAFErrorMacro("DICOM Archive", message);
    in.Error = message;
    announceNothing();
    return 0;
  };

  // Read and check every property before anything goes on the wire.
  Settings settings;
  std::string error;
  if (!in.ReadSettings(this, settings, error))
  {
    return fail(error);
  }
  if (!settings.ServerNamed)
  {
    // A source just made (GUI or pvpython) asks nothing; asking for data says what is missing.
    announceNothing();
    in.Error = error;
    return 1;
  }

  // Search, unless the same question was answered already; then the chosen series, if any.
  if (!in.Search(this, settings, error))
  {
    return fail(error);
  }
  if (this->SeriesInstanceUID.empty())
  {
    announceNothing();
    return 1;
  }
  const af::ArchiveSeries* chosen = in.Choose(this, error);
  if (!chosen)
  {
    return fail(error);
  }

  // Retrieve it once; only a series that its reader accepts enters the cache.
  af::CachedSeries cached;
  switch (in.Retrieve(this, settings, *chosen, cached, error))
  {
    case Internals::Outcome::Failed:
      return fail(error);
    case Internals::Outcome::Canceled:
      vtkWarningMacro("DICOM Archive: " << error);
      announceNothing();
      in.Error = "retrieval canceled";
      return 1;
    case Internals::Outcome::Done:
      break;
  }

  // Read the cached series as the reader of its modality reads it from disk.
  if (!in.OpenCached(this, cached, error))
  {
    return fail(error);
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
      vtkAFErrorMacro("DICOM Archive", in.Error);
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

