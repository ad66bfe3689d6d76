// The DIMSE transport (DCMTK's DcmSCU): C-ECHO, C-FIND at patient, study and series level, and
// C-GET of one series with its C-STORE sub-operations received on the same association.
#include "afArchiveClient.h"

#include <dcmtk/config/osconfig.h> // first, as DCMTK asks

#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcdict.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/diutil.h>
#include <dcmtk/dcmnet/scu.h>
#include <dcmtk/oflog/oflog.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>

namespace af
{
namespace
{
using detail::Clock;

// DCMTK logs to stderr by default; our errors carry what matters.
void QuietDcmtkOnce()
{
  static std::once_flag once;
  std::call_once(once, [] { OFLog::configure(OFLogger::FATAL_LOG_LEVEL); });
}

std::string Text(DcmItem* item, const DcmTagKey& tag)
{
  OFString value;
  if (item && item->findAndGetOFString(tag, value).good())
  {
    return std::string(value.c_str());
  }
  return std::string();
}

std::string Where(const ArchiveEndpoint& e)
{
  return "'" + e.CalledAETitle + "' at " + e.Host + ":" + std::to_string(e.Port);
}

// The storage SOP classes a C-GET may bring back: what the Medical Volume and Angiogram readers
// read. Each is offered with the transfer syntaxes GDCM decodes for them.
const char* const StorageClasses[] = {
  UID_CTImageStorage,
  UID_EnhancedCTImageStorage,
  UID_MRImageStorage,
  UID_EnhancedMRImageStorage,
  UID_XRayAngiographicImageStorage,
  UID_EnhancedXAImageStorage,
  UID_XRayRadiofluoroscopicImageStorage,
  UID_ComputedRadiographyImageStorage,
  UID_DigitalXRayImageStorageForPresentation,
  UID_DigitalXRayImageStorageForProcessing,
  UID_SecondaryCaptureImageStorage,
};

OFList<OFString> TransferSyntaxes(bool uncompressedOnly)
{
  OFList<OFString> list;
  list.push_back(UID_LittleEndianExplicitTransferSyntax);
  list.push_back(UID_LittleEndianImplicitTransferSyntax);
  if (!uncompressedOnly)
  {
    list.push_back(UID_JPEGProcess14SV1TransferSyntax);
    list.push_back(UID_JPEGProcess1TransferSyntax);
    list.push_back(UID_JPEGLSLosslessTransferSyntax);
    list.push_back(UID_JPEG2000LosslessOnlyTransferSyntax);
    list.push_back(UID_JPEG2000TransferSyntax);
    list.push_back(UID_RLELosslessTransferSyntax);
  }
  return list;
}

// Turns DCMTK's conditions into what the user should fix.
std::string AssociationError(const ArchiveEndpoint& e, const OFCondition& c)
{
  const std::string detail = c.text();
  if (c == DUL_ASSOCIATIONREJECTED)
  {
    return "the archive " + Where(e) + " rejected the association (" + detail +
      "); check CalledAETitle (the server's AE title) and CallingAETitle (ours, which the "
      "server must know)";
  }
  std::string lower = detail;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (lower.find("timeout") != std::string::npos || lower.find("timed out") != std::string::npos)
  {
    char seconds[32];
    std::snprintf(seconds, sizeof seconds, "%g", e.TimeoutSeconds);
    return "the archive at " + e.Host + ":" + std::to_string(e.Port) + " did not answer within " +
      seconds + " s (Timeout) (" + detail +
      "); check that Host and DICOMPort are the "
      "DICOM server's, or raise Timeout";
  }
  if (lower.find("refused") != std::string::npos || lower.find("connect") != std::string::npos ||
      lower.find("tcp") != std::string::npos || lower.find("host") != std::string::npos)
  {
    return "the archive is unreachable at " + e.Host + ":" + std::to_string(e.Port) + " (" +
      detail + "); check Host and DICOMPort and that the DICOM server runs";
  }
  return "no association with the archive " + Where(e) + ": " + detail;
}

/// DcmSCU with our C-STORE handling for C-GET: each instance is checked, then written into the
/// staging folder under its own UID; progress is reported and a cancel ends the session.
class ArchiveSCU : public DcmSCU
{
public:
  const ArchiveSeries* Wanted = nullptr;
  SeriesStaging* Staging = nullptr;
  const RetrieveProgress* Progress = nullptr;
  int Expected = -1;
  std::uint64_t Bytes = 0;
  bool Canceled = false;
  std::string StoreError, Modality;

  OFCondition handleSTORERequest(const T_ASC_PresentationContextID, DcmDataset* incoming,
                                 OFBool& continueSession, Uint16& status) override
  {
    std::unique_ptr<DcmDataset> dataset(incoming);
    status = STATUS_STORE_Refused_OutOfResources;
    if (!dataset || !this->Staging || !this->Wanted)
    {
      return DIMSE_NULLKEY;
    }
    std::string error;
    if (!this->StoreError.empty() || this->Canceled)
    {
      continueSession = OFFalse;
      return EC_Normal;
    }
    const std::string sop = Text(dataset.get(), DCM_SOPInstanceUID);
    if (Text(dataset.get(), DCM_SeriesInstanceUID) != this->Wanted->SeriesInstanceUID ||
        Text(dataset.get(), DCM_StudyInstanceUID) != this->Wanted->StudyInstanceUID)
    {
      this->StoreError = "the server sent instance '" + sop + "' of another series";
    }
    const std::string path = this->Staging->InstancePath(sop);
    if (this->StoreError.empty() && path.empty())
    {
      this->StoreError =
        "the server sent an instance whose SOPInstanceUID '" + sop + "' is not a UID";
    }
    if (this->StoreError.empty())
    {
      long number = 0;
      dataset->findAndGetLongInt(DCM_InstanceNumber, number);
      if (this->Modality.empty())
      {
        this->Modality = Text(dataset.get(), DCM_Modality);
      }
      DcmFileFormat file(dataset.release(), OFFalse); // takes the dataset
      const OFCondition saved = file.saveFile(path.c_str(), EXS_Unknown);
      if (saved.bad())
      {
        this->StoreError = "cannot write '" + path + "': " + saved.text();
      }
      else if (this->Staging->AddInstance(sop, static_cast<int>(number), error))
      {
        this->Bytes += this->Staging->Instances().back().Bytes;
        status = STATUS_Success;
      }
      else
      {
        this->StoreError = error;
      }
    }
    if (this->StoreError.empty() && this->Progress && *this->Progress &&
        !(*this->Progress)(static_cast<int>(this->Staging->Instances().size()), this->Expected,
                           this->Bytes))
    {
      this->Canceled = true;
    }
    continueSession = this->StoreError.empty() && !this->Canceled;
    return EC_Normal;
  }

  OFCondition handleCGETResponse(const T_ASC_PresentationContextID presID,
                                 RetrieveResponse* response, OFBool& continueSession) override
  {
    if (response && response->m_status == STATUS_Pending)
    {
      const int total = response->m_numberOfRemainingSubops + response->m_numberOfCompletedSubops +
        response->m_numberOfFailedSubops + response->m_numberOfWarningSubops;
      this->Expected = std::max(this->Expected, total);
    }
    return DcmSCU::handleCGETResponse(presID, response, continueSession);
  }
};

/// Configure and open one association for the given abstract syntaxes.
std::string Connect(ArchiveSCU& scu, const ArchiveEndpoint& e, bool withStorage)
{
  QuietDcmtkOnce();
  if (!dcmDataDict.isDictionaryLoaded())
  {
    return "DCMTK's data dictionary is not loaded; install libdcmtk17 or set DCMDICTPATH";
  }
  // DCMTK counts whole seconds.
  const Uint32 timeout = static_cast<Uint32>(std::max(1.0, std::ceil(e.TimeoutSeconds)));
  scu.setAETitle(e.CallingAETitle.c_str());
  scu.setPeerAETitle(e.CalledAETitle.c_str());
  scu.setPeerHostName(e.Host.c_str());
  scu.setPeerPort(static_cast<Uint16>(e.Port));
  scu.setConnectionTimeout(static_cast<Sint32>(timeout));
  scu.setACSETimeout(timeout);
  scu.setDIMSEBlockingMode(DIMSE_NONBLOCKING);
  scu.setDIMSETimeout(timeout);
  scu.setStorageMode(DCMSCU_STORAGE_DISK);
  const OFList<OFString> plain = TransferSyntaxes(true);
  scu.addPresentationContext(UID_VerificationSOPClass, plain);
  scu.addPresentationContext(UID_FINDPatientRootQueryRetrieveInformationModel, plain);
  scu.addPresentationContext(UID_FINDStudyRootQueryRetrieveInformationModel, plain);
  if (withStorage)
  {
    scu.addPresentationContext(UID_GETStudyRootQueryRetrieveInformationModel, plain);
    const OFList<OFString> all = TransferSyntaxes(false);
    for (const char* sopClass : StorageClasses)
    {
      scu.addPresentationContext(sopClass, all, ASC_SC_ROLE_SCP);
    }
  }
  OFCondition c = scu.initNetwork();
  if (c.bad())
  {
    return "cannot start DICOM networking: " + std::string(c.text());
  }
  c = scu.negotiateAssociation();
  if (c.bad())
  {
    return AssociationError(e, c);
  }
  return std::string();
}

const char* StatusMeaning(Uint16 status)
{
  switch (status & 0xF000)
  {
    case 0xA000:
      return status == 0xA700 ? "out of resources" : "refused (identifier or SOP class)";
    case 0xC000:
      return "unable to process";
    case 0xB000:
      return "completed with failures";
    default:
      return status == 0x0122 ? "SOP class not supported" : "failed";
  }
}

/// One C-FIND; each pending answer's identifier goes to found.
std::string Find(ArchiveSCU& scu, const ArchiveEndpoint& e, const char* model, DcmDataset& keys,
                 std::vector<std::unique_ptr<DcmDataset>>& found)
{
  const T_ASC_PresentationContextID id = scu.findPresentationContextID(model, "");
  if (id == 0)
  {
    return "the archive " + Where(e) + " does not offer this C-FIND information model";
  }
  OFList<QRResponse*> responses;
  const OFCondition c = scu.sendFINDRequest(id, &keys, &responses);
  std::string error;
  Uint16 last = 0;
  for (QRResponse* r : responses)
  {
    last = r->m_status;
    if (r->m_dataset && DICOM_PENDING_STATUS(r->m_status))
    {
      found.emplace_back(new DcmDataset(*r->m_dataset));
    }
    delete r;
  }
  if (c.bad())
  {
    return "the archive " + Where(e) + " broke off the query: " + std::string(c.text());
  }
  if (last != STATUS_Success && !DICOM_PENDING_STATUS(last))
  {
    char hex[8];
    std::snprintf(hex, sizeof hex, "%04X", last);
    return "the archive " + Where(e) + " refused the query (status 0x" + hex + ", " +
      StatusMeaning(last) + "); check that it lets CallingAETitle '" + e.CallingAETitle +
      "' query it";
  }
  return error;
}

void PutKey(DcmDataset& keys, const DcmTagKey& tag, const std::string& value)
{
  keys.putAndInsertString(tag, value.c_str());
}
} // namespace

namespace detail
{
ArchiveResult DimseEcho(const ArchiveEndpoint& e, std::string& status)
{
  const auto start = Clock::now();
  ArchiveResult result;
  ArchiveSCU scu;
  result.Error = Connect(scu, e, false);
  if (result.Error.empty())
  {
    const T_ASC_PresentationContextID id =
      scu.findPresentationContextID(UID_VerificationSOPClass, "");
    const OFCondition c = id ? scu.sendECHORequest(id) : NET_EC_NoAcceptablePresentationContexts;
    if (c.bad())
    {
      result.Error = "the archive " + Where(e) + " did not answer C-ECHO: " + std::string(c.text());
    }
    scu.releaseAssociation();
  }
  detail::Finish(result, start);
  if (result.Ok)
  {
    status = detail::Answered(Where(e), "C-ECHO", result.Seconds);
  }
  return result;
}

ArchiveResult DimseFind(const ArchiveEndpoint& e, const ArchiveQuery& q,
                        std::vector<ArchiveSeries>& patients, std::vector<ArchiveSeries>& studies,
                        std::vector<ArchiveSeries>& series, int maxStudies)
{
  const auto start = Clock::now();
  ArchiveResult result;
  patients.clear();
  studies.clear();
  series.clear();
  ArchiveSCU scu;
  result.Error = Connect(scu, e, false);
  std::string range;
  BuildDateRange(q.StudyDateFrom, q.StudyDateTo, range, result.Error);

  // Patient level (Patient Root): who matches the patient keys.
  if (result.Error.empty())
  {
    DcmDataset keys;
    PutKey(keys, DCM_QueryRetrieveLevel, "PATIENT");
    PutKey(keys, DCM_PatientID, q.PatientID);
    PutKey(keys, DCM_PatientName, q.PatientName);
    PutKey(keys, DCM_PatientBirthDate, "");
    std::vector<std::unique_ptr<DcmDataset>> found;
    result.Error = Find(scu, e, UID_FINDPatientRootQueryRetrieveInformationModel, keys, found);
    for (const auto& d : found)
    {
      ArchiveSeries p;
      p.PatientID = Text(d.get(), DCM_PatientID);
      p.PatientName = Text(d.get(), DCM_PatientName);
      p.PatientBirthDate = Text(d.get(), DCM_PatientBirthDate);
      patients.push_back(p);
    }
  }
  // Study level (Study Root): the patient keys, the date range, the accession number.
  if (result.Error.empty())
  {
    DcmDataset keys;
    PutKey(keys, DCM_QueryRetrieveLevel, "STUDY");
    PutKey(keys, DCM_PatientID, q.PatientID);
    PutKey(keys, DCM_PatientName, q.PatientName);
    PutKey(keys, DCM_PatientBirthDate, "");
    PutKey(keys, DCM_StudyDate, range);
    PutKey(keys, DCM_AccessionNumber, q.AccessionNumber);
    PutKey(keys, DCM_StudyInstanceUID, q.StudyInstanceUID);
    PutKey(keys, DCM_StudyDescription, "");
    PutKey(keys, DCM_ModalitiesInStudy, q.Modality);
    std::vector<std::unique_ptr<DcmDataset>> found;
    result.Error = Find(scu, e, UID_FINDStudyRootQueryRetrieveInformationModel, keys, found);
    for (const auto& d : found)
    {
      ArchiveSeries s;
      s.PatientID = Text(d.get(), DCM_PatientID);
      s.PatientName = Text(d.get(), DCM_PatientName);
      s.PatientBirthDate = Text(d.get(), DCM_PatientBirthDate);
      s.StudyInstanceUID = Text(d.get(), DCM_StudyInstanceUID);
      s.StudyDate = Text(d.get(), DCM_StudyDate);
      s.StudyDescription = Text(d.get(), DCM_StudyDescription);
      s.AccessionNumber = Text(d.get(), DCM_AccessionNumber);
      if (IsValidUid(s.StudyInstanceUID) && static_cast<int>(studies.size()) < maxStudies)
      {
        studies.push_back(s);
      }
    }
  }
  // Series level, study by study: the modality.
  for (std::size_t i = 0; result.Error.empty() && i < studies.size(); ++i)
  {
    DcmDataset keys;
    PutKey(keys, DCM_QueryRetrieveLevel, "SERIES");
    PutKey(keys, DCM_StudyInstanceUID, studies[i].StudyInstanceUID);
    PutKey(keys, DCM_SeriesInstanceUID, "");
    PutKey(keys, DCM_SeriesNumber, "");
    PutKey(keys, DCM_SeriesDescription, "");
    PutKey(keys, DCM_Modality, q.Modality);
    PutKey(keys, DCM_NumberOfSeriesRelatedInstances, "");
    std::vector<std::unique_ptr<DcmDataset>> found;
    result.Error = Find(scu, e, UID_FINDStudyRootQueryRetrieveInformationModel, keys, found);
    for (const auto& d : found)
    {
      ArchiveSeries s = studies[i];
      s.SeriesInstanceUID = Text(d.get(), DCM_SeriesInstanceUID);
      s.SeriesNumber = Text(d.get(), DCM_SeriesNumber);
      s.SeriesDescription = Text(d.get(), DCM_SeriesDescription);
      s.Modality = Text(d.get(), DCM_Modality);
      long count = -1;
      if (d->findAndGetLongInt(DCM_NumberOfSeriesRelatedInstances, count).bad())
      {
        count = -1;
      }
      s.NumberOfInstances = static_cast<int>(count);
      // A server that ignores the Modality key is filtered here.
      if (IsValidUid(s.SeriesInstanceUID) && (q.Modality.empty() || s.Modality == q.Modality))
      {
        series.push_back(s);
      }
    }
  }
  if (scu.isConnected())
  {
    scu.releaseAssociation();
  }
  detail::Finish(result, start);
  return result;
}

ArchiveResult DimseRetrieve(const ArchiveEndpoint& e, const ArchiveSeries& wanted,
                            SeriesStaging& staging, const RetrieveProgress& progress)
{
  const auto start = Clock::now();
  ArchiveResult result;
  ArchiveSCU scu;
  scu.Wanted = &wanted;
  scu.Staging = &staging;
  scu.Progress = &progress;
  scu.Expected = wanted.NumberOfInstances;
  result.Error = Connect(scu, e, true);
  if (result.Error.empty())
  {
    const T_ASC_PresentationContextID id =
      scu.findPresentationContextID(UID_GETStudyRootQueryRetrieveInformationModel, "");
    if (id == 0)
    {
      result.Error = "the archive " + Where(e) +
        " does not offer C-GET (Study Root); enable "
        "C-GET for CallingAETitle '" +
        e.CallingAETitle + "' on the server";
    }
    else
    {
      DcmDataset keys;
      PutKey(keys, DCM_QueryRetrieveLevel, "SERIES");
      PutKey(keys, DCM_StudyInstanceUID, wanted.StudyInstanceUID);
      PutKey(keys, DCM_SeriesInstanceUID, wanted.SeriesInstanceUID);
      OFList<RetrieveResponse*> responses;
      const OFCondition c = scu.sendCGETRequest(id, &keys, &responses);
      Uint16 last = 0, failed = 0;
      for (RetrieveResponse* r : responses)
      {
        last = r->m_status;
        failed = r->m_numberOfFailedSubops;
        delete r;
      }
      if (scu.Canceled)
      {
        result.Canceled = true;
        result.Error = "retrieval canceled";
      }
      else if (!scu.StoreError.empty())
      {
        result.Error = scu.StoreError;
      }
      else if (c.bad())
      {
        result.Error = "the transfer from " + Where(e) + " broke off after " +
          std::to_string(staging.Instances().size()) + " instances (" + c.text() +
          "); nothing was kept; retrieve again when the server is back";
      }
      else if (last != STATUS_Success)
      {
        char hex[8];
        std::snprintf(hex, sizeof hex, "%04X", last);
        result.Error = "the archive " + Where(e) + " did not complete the C-GET (status 0x" + hex +
          ", " + StatusMeaning(last) + ", " + std::to_string(failed) +
          " instances failed); check that it lets '" + e.CallingAETitle + "' retrieve";
      }
    }
    // A finished transfer is released; a broken, refused or canceled one is aborted, which
    // also stops the server's remaining sub-operations.
    if (result.Error.empty())
    {
      scu.releaseAssociation();
    }
    else if (scu.isConnected())
    {
      scu.abortAssociation();
    }
  }
  result.Bytes = scu.Bytes;
  result.Modality = scu.Modality;
  detail::Finish(result, start);
  return result;
}

bool AdoptInstanceFile(const std::string& path, const ArchiveSeries& wanted, SeriesStaging& staging,
                       std::string& modality, std::string& error)
{
  QuietDcmtkOnce();
  namespace fs = std::filesystem;
  DcmFileFormat file;
  const OFCondition c = file.loadFile(path.c_str());
  DcmDataset* d = file.getDataset();
  std::string sop = Text(d, DCM_SOPInstanceUID);
  std::error_code ec;
  if (c.bad())
  {
    error = "the server sent a part that is not a DICOM file (" + std::string(c.text()) + ")";
  }
  else if (Text(d, DCM_SeriesInstanceUID) != wanted.SeriesInstanceUID ||
           Text(d, DCM_StudyInstanceUID) != wanted.StudyInstanceUID)
  {
    error = "the server sent instance '" + sop + "' of another series";
  }
  else if (staging.InstancePath(sop).empty())
  {
    error = "the server sent an instance whose SOPInstanceUID '" + sop + "' is not a UID";
  }
  else
  {
    long number = 0;
    d->findAndGetLongInt(DCM_InstanceNumber, number);
    if (modality.empty())
    {
      modality = Text(d, DCM_Modality);
    }
    fs::rename(path, staging.InstancePath(sop), ec);
    if (ec)
    {
      error = "cannot keep instance '" + sop + "': " + ec.message();
    }
    else
    {
      return staging.AddInstance(sop, static_cast<int>(number), error);
    }
  }
  fs::remove(path, ec);
  return false;
}
} // namespace detail

ArchiveResult EchoArchive(const ArchiveEndpoint& e, std::string& status)
{
  return e.Transport == ArchiveTransport::Dimse ? detail::DimseEcho(e, status)
                                                : detail::WebEcho(e, status);
}

ArchiveResult FindArchiveSeries(const ArchiveEndpoint& e, const ArchiveQuery& q,
                                std::vector<ArchiveSeries>& patients,
                                std::vector<ArchiveSeries>& studies,
                                std::vector<ArchiveSeries>& series, int maxStudies)
{
  return e.Transport == ArchiveTransport::Dimse
    ? detail::DimseFind(e, q, patients, studies, series, maxStudies)
    : detail::WebFind(e, q, patients, studies, series, maxStudies);
}

ArchiveResult RetrieveArchiveSeries(const ArchiveEndpoint& e, const ArchiveSeries& series,
                                    SeriesStaging& staging, const RetrieveProgress& progress)
{
  return e.Transport == ArchiveTransport::Dimse
    ? detail::DimseRetrieve(e, series, staging, progress)
    : detail::WebRetrieve(e, series, staging, progress);
}
} // namespace af
