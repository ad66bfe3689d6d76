/**
 * @class vtkAFMedicalVolumeReader
 * @brief Reads a CT or MR volume with its true geometry: a DICOM series or a NIfTI-1/2 file.
 *
 * FileName is a NIfTI file (`.nii`, `.nii.gz`, `.hdr`), a DICOM file (its folder's series that
 * holds it is read), or a folder of DICOM files (the series named by SeriesUID, else the first
 * one). DICOM slices are sorted along their normal; geometry comes from ImagePositionPatient,
 * ImageOrientationPatient and PixelSpacing (LPS mm); rescale slope and intercept are applied (HU
 * for CT). A gantry-tilted series keeps its sheared grid: the direction matrix's third column is
 * the step between slices, not the slice normal. NIfTI geometry comes from the sform, else the
 * qform, else pixdim, converted from RAS to LPS; scl_slope and scl_inter are applied; a 4D file is
 * a time series.
 *
 * Output: vtkImageData with origin, spacing and direction set, point array "Intensity" (float).
 * Field data: "GeometrySource" (DICOM, sform, qform or pixdim), "GantryTilt" (degrees),
 * "SliceStep" and "SliceNormal" (LPS mm), and for DICOM "Modality", "SeriesDescription",
 * "SeriesInstanceUID", "RescaleSlope", "RescaleIntercept".
 *
 * @warning A series with missing slices (a gap larger than 1.5 steps), duplicate positions or
 * mixed orientations is refused with a message naming the files; choose another series.
 * @sa afNifti.h, afSliceGeometry.h
 */
#ifndef vtkAFMedicalVolumeReader_h
#define vtkAFMedicalVolumeReader_h

#include "AngioFusionMedicalVolumeModule.h"

#include <vtkImageAlgorithm.h>
#include <vtkNew.h>
#include <vtkStringArray.h>

#include <memory>
#include <string>
#include <vector>

namespace af
{
struct DicomSeriesInfo;
}

class ANGIOFUSIONMEDICALVOLUME_EXPORT vtkAFMedicalVolumeReader : public vtkImageAlgorithm
{
public:
  static vtkAFMedicalVolumeReader* New();
  vtkTypeMacro(vtkAFMedicalVolumeReader, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them: the reader reads the extent it is
  /// asked for, so that on ParaView's MPI ranks each reads its own piece of the volume (its
  /// slices) and AngioFusion's filters, which ask for the whole extent on the first rank, get the
  /// whole volume there. An exception in one (an allocation that fails, say) becomes an error
  /// and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// A NIfTI file, a DICOM file, or a folder of DICOM files. Default none.
  vtkSetStdStringFromCharMacro(FileName);
  const char* GetFileName() const { return this->FileName.c_str(); }
  ///@}

  ///@{
  /// The DICOM series to read, by the identifier GetSeriesUID(i) lists. Empty or "Automatic"
  /// (default): the series that holds FileName when it is a file, else the folder's first series.
  void SetSeriesUID(const char* uid);
  const char* GetSeriesUIDSelection() const { return this->SeriesUID.c_str(); }
  ///@}

  ///@{
  /// The series found in FileName's folder, after UpdateInformation().
  int GetNumberOfSeries() const { return static_cast<int>(this->SeriesUIDs.size()); }
  const char* GetSeriesUID(int i) const;
  const char* GetSeriesDescription(int i) const;
  /// The same lists as arrays, for ParaView's information properties.
  vtkStringArray* GetSeriesUIDList();
  vtkStringArray* GetSeriesDescriptionList();
  ///@}

  ///@{
  /// The geometry found, after UpdateInformation(): tilt (degrees) between the slice step and the
  /// slice normal, and the step vector (LPS mm).
  vtkGetMacro(GantryTilt, double);
  vtkGetVector3Macro(SliceStep, double);
  ///@}

  /// 1 for files this reader can open (NIfTI magic or a DICOM preamble), else 0; 0 for a DICOM
  /// projection radiograph (modality XA, RF, CR or DX), which is the Angiogram Reader's.
  int CanReadFile(const char* name);

protected:
  vtkAFMedicalVolumeReader();
  ~vtkAFMedicalVolumeReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;
  std::string SeriesUID;
  std::vector<std::string> SeriesUIDs, SeriesDescriptions;
  double GantryTilt = 0.0;
  double SliceStep[3] = { 0.0, 0.0, 0.0 };
  vtkNew<vtkStringArray> SeriesUIDArray, SeriesDescriptionArray;

private:
  vtkAFMedicalVolumeReader(const vtkAFMedicalVolumeReader&) = delete;
  void operator=(const vtkAFMedicalVolumeReader&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;

  /// The DICOM series of the folder RequestInformation reads.
  struct SeriesListing;
  /// False, with the message, when FileName names nothing to read.
  bool CheckFileName(std::string& error) const;
  /// Reads a NIfTI header and its geometry, and announces its time steps.
  bool ReadNiftiInformation(vtkInformation* info, std::string& error);
  /// Lists the DICOM series of FileName's folder (or of FileName, a folder).
  bool ListSeries(bool isFolder, SeriesListing& listing, std::string& error) const;
  /// Keeps the series found and chooses one: SeriesUID's, else FileName's, else the first.
  bool ChooseSeries(bool isFolder, const SeriesListing& listing, const af::DicomSeriesInfo*& chosen,
                    std::string& error);
  /// Reads the geometry of the chosen series, saying which damaged files were left out.
  bool ReadSeriesGeometry(const af::DicomSeriesInfo& chosen, const SeriesListing& listing,
                          std::string& error);
  /// Reads the slices asked for of the NIfTI time point the pipeline asks for.
  bool ReadNiftiSlices(vtkInformation* info, vtkImageData* output, int firstSlice, int slices,
                       std::vector<float>& voxels);
  /// Decodes the slices asked for of the DICOM series, with progress and abort.
  bool ReadDicomSlices(int firstSlice, int slices, std::vector<float>& voxels);
  /// Sets the output's grid of `extent` and its "Intensity" array from the voxels.
  void FillVolume(vtkImageData* output, int extent[6], const std::vector<float>& voxels) const;
  /// Adds the geometry's source and steps, and a DICOM series' attributes, to the field data.
  void AddFieldData(vtkImageData* output) const;
};

#endif
