/**
 * @class vtkAFDICOMArchive
 * @brief Finds CT, MR and angiogram series on a DICOM archive (PACS), retrieves the chosen one
 * once into a local cache and reads it with the Medical Volume Reader or the Angiogram Reader.
 *
 * Transport 0 (DIMSE) talks DICOM's upper layer protocol to Host:Port with CalledAETitle (the
 * server's) and CallingAETitle (ours): C-ECHO, C-FIND at patient, study and series level, and
 * C-GET of a series (no storage SCP of our own and no port back to us, unlike C-MOVE). Transport
 * 1 (DICOMweb) uses QIDO-RS and WADO-RS under DICOMwebURL. The matching keys are PatientID,
 * PatientName and AccessionNumber ("*" and "?" wildcards), a StudyDateFrom/StudyDateTo range,
 * Modality and StudyInstanceUID; empty keys match everything.
 *
 * After UpdateInformation() the information lists hold the matching patients, studies and
 * series. Setting SeriesInstanceUID to one of them retrieves it (once) into
 * CacheFolder/<study>/<series>/: the instances arrive in a staging folder, each is checked to
 * belong to the series, the reader then reads the whole series there, and only a series that
 * passes is renamed into place with its completion marker. CT, MR and other volumes are read by
 * vtkAFMedicalVolumeReader (true geometry, gantry-tilt shear kept), XA, RF, CR and DX by
 * vtkAFAngiogramReader (frame Frame of the first instance), so the output is exactly what reading
 * the cached files from disk gives.
 *
 * Output: vtkImageData, as the reader of the series' modality makes it. Empty while no series is
 * chosen.
 *
 * @warning The server is asked again only when a query key, the transport or the server
 * changed (or Refresh is raised). Credentials, TLS and C-MOVE are not supported.
 * @sa afArchiveClient.h, afArchiveCache.h, vtkAFMedicalVolumeReader, vtkAFAngiogramReader
 */
#ifndef vtkAFDICOMArchive_h
#define vtkAFDICOMArchive_h

#include "AngioFusionArchiveModule.h"

#include <vtkImageAlgorithm.h>
#include <vtkNew.h>
#include <vtkStringArray.h>

#include <memory>
#include <string>

class ANGIOFUSIONARCHIVE_EXPORT vtkAFDICOMArchive : public vtkImageAlgorithm
{
public:
  static vtkAFDICOMArchive* New();
  vtkTypeMacro(vtkAFDICOMArchive, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// 0: DIMSE (C-ECHO, C-FIND, C-GET), 1: DICOMweb (QIDO-RS, WADO-RS). Default 0.
  vtkSetClampMacro(Transport, int, 0, 1);
  vtkGetMacro(Transport, int);
  ///@}

  ///@{
  /// The DICOM server's host name or address (DIMSE). Default empty: nothing is asked until set.
  vtkSetStdStringFromCharMacro(Host);
  const char* GetHost() const { return this->Host.c_str(); }
  /// Its DICOM port (DIMSE). Default 4242. (In python DICOMPort: a proxy's Port is its output.)
  vtkSetMacro(Port, int);
  vtkGetMacro(Port, int);
  /// The server's AE title (DIMSE). Default "ORTHANC".
  vtkSetStdStringFromCharMacro(CalledAETitle);
  const char* GetCalledAETitle() const { return this->CalledAETitle.c_str(); }
  /// Our AE title, which the server must know (DIMSE). Default "ANGIOFUSION".
  vtkSetStdStringFromCharMacro(CallingAETitle);
  const char* GetCallingAETitle() const { return this->CallingAETitle.c_str(); }
  /// The DICOMweb root (DICOMweb), such as "http://127.0.0.1:8042/dicom-web". Default empty:
  /// nothing is asked until set.
  vtkSetStdStringFromCharMacro(DICOMwebURL);
  const char* GetDICOMwebURL() const { return this->DICOMwebURL.c_str(); }
  /// Seconds to wait for a connection and the longest silence during a transfer. Default 30.
  vtkSetMacro(Timeout, double);
  vtkGetMacro(Timeout, double);
  ///@}

  ///@{
  /// The folder retrieved series are kept in. Default empty: the user's cache folder
  /// ($XDG_CACHE_HOME or ~/.cache)/AngioFusion/archive.
  vtkSetStdStringFromCharMacro(CacheFolder);
  const char* GetCacheFolder() const { return this->CacheFolder.c_str(); }
  ///@}

  ///@{
  /// Matching keys; empty (default) matches everything. PatientID, PatientName and
  /// AccessionNumber take "*" and "?" wildcards; dates are YYYYMMDD or YYYY-MM-DD, either end of
  /// the range may be empty; Modality is one value (CT, MR, XA...).
  vtkSetStdStringFromCharMacro(PatientID);
  const char* GetPatientID() const { return this->PatientID.c_str(); }
  vtkSetStdStringFromCharMacro(PatientName);
  const char* GetPatientName() const { return this->PatientName.c_str(); }
  vtkSetStdStringFromCharMacro(StudyDateFrom);
  const char* GetStudyDateFrom() const { return this->StudyDateFrom.c_str(); }
  vtkSetStdStringFromCharMacro(StudyDateTo);
  const char* GetStudyDateTo() const { return this->StudyDateTo.c_str(); }
  vtkSetStdStringFromCharMacro(AccessionNumber);
  const char* GetAccessionNumber() const { return this->AccessionNumber.c_str(); }
  vtkSetStdStringFromCharMacro(Modality);
  const char* GetModality() const { return this->Modality.c_str(); }
  vtkSetStdStringFromCharMacro(StudyInstanceUID);
  const char* GetStudyInstanceUID() const { return this->StudyInstanceUID.c_str(); }
  ///@}

  ///@{
  /// The series to retrieve and read, one of GetSeriesUIDList() (or a line of
  /// GetSeriesChoiceList(), whose first word is the UID). Empty or "None" (default): query only.
  void SetSeriesInstanceUID(const char* uid);
  const char* GetSeriesInstanceUID() const { return this->SeriesInstanceUID.c_str(); }
  /// The frame of an angiogram to read, 0-based. Default 0.
  vtkSetMacro(Frame, int);
  vtkGetMacro(Frame, int);
  /// Any change asks the server again with the same keys. Default 0.
  vtkSetMacro(Refresh, int);
  vtkGetMacro(Refresh, int);
  ///@}

  ///@{
  /// After UpdateInformation(): "None" and the matching series' UIDs, their descriptions, the
  /// matching studies and patients (one line each), the server's answer to C-ECHO, the chosen
  /// series' cache folder, and the last retrieval's time (s), instances and bytes.
  vtkStringArray* GetSeriesUIDList();
  vtkStringArray* GetSeriesDescriptionList();
  /// The GUI's list: "None  (query only...)", then "UID  description" per series; choosing a
  /// line sets SeriesInstanceUID to its first word.
  vtkStringArray* GetSeriesChoiceList();
  vtkStringArray* GetStudyList();
  vtkStringArray* GetPatientList();
  const char* GetServerStatus() const { return this->ServerStatus.c_str(); }
  const char* GetCachedSeriesFolder() const { return this->CachedSeriesFolder.c_str(); }
  vtkGetMacro(RetrievalSeconds, double);
  vtkGetMacro(RetrievedInstances, int);
  vtkGetMacro(RetrievedBytes, double);
  ///@}

protected:
  vtkAFDICOMArchive();
  ~vtkAFDICOMArchive() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Transport = 0;
  std::string Host;
  int Port = 4242;
  std::string CalledAETitle = "ORTHANC";
  std::string CallingAETitle = "ANGIOFUSION";
  std::string DICOMwebURL;
  double Timeout = 30.0;
  std::string CacheFolder;
  std::string PatientID, PatientName, StudyDateFrom, StudyDateTo, AccessionNumber, Modality,
    StudyInstanceUID;
  std::string SeriesInstanceUID;
  int Frame = 0;
  int Refresh = 0;

  std::string ServerStatus, CachedSeriesFolder;
  double RetrievalSeconds = 0.0;
  int RetrievedInstances = 0;
  double RetrievedBytes = 0.0;
  vtkNew<vtkStringArray> SeriesUIDArray, SeriesDescriptionArray, SeriesChoiceArray, StudyArray,
    PatientArray;

private:
  vtkAFDICOMArchive(const vtkAFDICOMArchive&) = delete;
  void operator=(const vtkAFDICOMArchive&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;
};

#endif
