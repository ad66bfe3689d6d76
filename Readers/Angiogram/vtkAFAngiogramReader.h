/**
 * @class vtkAFAngiogramReader
 * @brief Reads one frame of an X-ray angiogram (DICOM XA, RF, CR, DX; PNG; TIFF) in pixel
 * coordinates, with its acquisition geometry as field data.
 *
 * FileName is a DICOM Part 10 file (single- or multi-frame, uncompressed or any compression GDCM
 * decodes), an 8- or 16-bit greyscale PNG, or a greyscale TIFF (8/16-bit integer or 32-bit
 * float; a multi-page TIFF holds frames). Frame selects the frame (default 0).
 *
 * Geometry comes from the DICOM header (ImagerPixelSpacing (0018,1164), else PixelSpacing
 * (0028,0030); DistanceSourceToDetector (0018,1110); DistanceSourceToPatient (0018,1111);
 * PositionerPrimaryAngle and PositionerSecondaryAngle (0018,1510/1511); ViewPosition) and from a
 * JSON sidecar: SidecarFileName, else "<FileName>.json", else FileName with its extension replaced
 * by ".json" (see afAngiogramMetadata.h for its keys). The sidecar's values replace the header's.
 *
 * Output: vtkImageData, dimensions columns x rows x 1, origin (0, 0, 0), spacing (1, 1, 1): the
 * point (u, v, 0) is pixel column u, row v of the stored image, (0, 0) the centre of the first
 * stored pixel (no row flip). Point array "Intensity": unsigned short for unsigned 8/16-bit data,
 * float otherwise (as stored; DICOM rescale applied by GDCM). Field data: "Modality",
 * "FrameCount", "Frame", "MetadataSource" (DICOM, sidecar, DICOM+sidecar, none), and where known
 * "PixelSpacing" (du, dv mm), "PixelSpacingSource", "ImagerPixelSpacing" (detector plane),
 * "SourceToDetectorDistance", "SourceToPatientDistance" (mm), "PrimaryAngle", "SecondaryAngle"
 * (degrees), "ViewName", "PhotometricInterpretation", "ProjectionMatrix" (3x4 row-major, from
 * the sidecar). An array that is absent was not recorded.
 *
 * @warning Colour images, DICOM files without the Part 10 preamble, deflated DICOM, and the
 * per-frame functional groups of enhanced XA are not read. Positioner angle increments of a
 * rotational run are not applied.
 * @sa afAngiogramMetadata.h, afAngiogramDicom.h, vtkAFFiducialReader
 */
#ifndef vtkAFAngiogramReader_h
#define vtkAFAngiogramReader_h

#include "AngioFusionAngiogramModule.h"

#include <vtkImageAlgorithm.h>

#include <memory>
#include <string>
#include <vector>

namespace af
{
struct AngiogramMetadataResult;
}

class ANGIOFUSIONANGIOGRAM_EXPORT vtkAFAngiogramReader : public vtkImageAlgorithm
{
public:
  static vtkAFAngiogramReader* New();
  vtkTypeMacro(vtkAFAngiogramReader, vtkImageAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// The angiogram: a DICOM, PNG or TIFF file. Default none.
  vtkSetStdStringFromCharMacro(FileName);
  const char* GetFileName() const { return this->FileName.c_str(); }
  ///@}

  ///@{
  /// A JSON sidecar to use instead of the one found next to FileName. Default empty (look for
  /// "<FileName>.json", then FileName with ".json" for its extension).
  vtkSetStdStringFromCharMacro(SidecarFileName);
  const char* GetSidecarFileName() const { return this->SidecarFileName.c_str(); }
  ///@}

  ///@{
  /// The frame to read, 0-based. Default 0.
  vtkSetMacro(Frame, int);
  vtkGetMacro(Frame, int);
  ///@}

  ///@{
  /// After UpdateInformation(): the number of frames in FileName, and [0, frames - 1].
  vtkGetMacro(NumberOfFrames, int);
  vtkGetVector2Macro(FrameRange, int);
  ///@}

  /// 1 for a DICOM projection radiograph (XA, RF, CR, DX), or a greyscale PNG or TIFF (by its
  /// header) with a JSON sidecar beside it; else 0, so that File > Open leaves colour and ordinary
  /// images to ParaView's readers.
  int CanReadFile(const char* name);

protected:
  vtkAFAngiogramReader();
  ~vtkAFAngiogramReader() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;
  std::string SidecarFileName;
  int Frame = 0;
  int NumberOfFrames = 0;
  int FrameRange[2] = { 0, 0 };

private:
  vtkAFAngiogramReader(const vtkAFAngiogramReader&) = delete;
  void operator=(const vtkAFAngiogramReader&) = delete;

  struct Internals;
  std::unique_ptr<Internals> Internal;

  /// What the image file's header gives the phases of RequestInformation after it.
  struct ImageHeader;
  /// False, with the message, when FileName names no file to read.
  bool CheckFileName(std::string& error) const;
  /// Reads the header of the DICOM, PNG or TIFF file: its size, frames and pixel type.
  bool ReadImageHeader(ImageHeader& header, std::string& error);
  /// Reads a DICOM header and the metadata of its attributes, warning of what is not honoured.
  bool ReadDicomHeader(ImageHeader& header, std::string& error);
  /// Checks a PNG or TIFF file as a whole and makes the VTK reader that decodes it.
  bool OpenRaster(std::string& error);
  /// Reads the PNG or TIFF header with the VTK reader, within the bytes this reader decodes.
  bool ReadRasterHeader(ImageHeader& header, std::string& error);
  /// The sidecar: SidecarFileName, else the first candidate beside FileName that exists.
  bool FindSidecar(std::string& sidecarPath, std::string& error) const;
  /// Combines the header's metadata with the sidecar's, which must describe this image's size.
  bool CombineMetadata(const af::AngiogramMetadataResult& header, const std::string& sidecarPath,
                       std::string& error);
  /// Sets NumberOfFrames and FrameRange; false, with the message, when Frame is outside them.
  bool SetFrames(int frames, std::string& error);
  /// Decodes the frame Frame: from the DICOM file, else from the PNG or TIFF reader.
  bool ReadPixels(std::vector<float>& pixels, std::string& error);
  /// Decodes the frame from the PNG or TIFF reader, one grey value per pixel, row 0 first.
  bool ReadRasterPixels(std::vector<float>& pixels, std::string& error);
  /// Sets the output's grid (pixel units) and its "Intensity" array from the pixels.
  void FillImage(vtkImageData* output, const std::vector<float>& pixels) const;
  /// Adds the metadata that is known, and only that, to the output's field data.
  void AddFieldData(vtkImageData* output) const;
};

#endif
