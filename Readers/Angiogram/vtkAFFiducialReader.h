/**
 * @class vtkAFFiducialReader
 * @brief Reads labelled 3D points (fiducials, landmarks, picked targets) from CSV, 3D Slicer
 * markups (.fcsv) or markups JSON (.mrk.json).
 *
 * The formats and their coordinate systems are described in afFiducialFile.h. With ConvertToLPS
 * on (default) points stored in RAS are expressed in LPS (x and y negated), the coordinates
 * AngioFusion works in; off, they stay as stored.
 *
 * Output: vtkPolyData, one vertex cell per point (file order), point array "Label" (strings,
 * unique; a point without a label is "F-<n>", n its 1-based position). Field data:
 * "CoordinateSystem" (of the output: LPS or RAS), "StoredCoordinateSystem" (as in the file) and
 * "FiducialFormat" (CSV, FCSV, MarkupsJSON).
 *
 * @warning A malformed file (missing columns, text where a number belongs, a repeated label, an
 * unknown coordinate system) stops the reader with the file's line (or the JSON path) and an empty
 * output. Only the first markup of a .mrk.json file is read.
 * @sa afFiducialFile.h, vtkAFLandmarkRegistration
 */
#ifndef vtkAFFiducialReader_h
#define vtkAFFiducialReader_h

#include "AngioFusionAngiogramModule.h"

#include <vtkPolyDataAlgorithm.h>

#include <string>

class ANGIOFUSIONANGIOGRAM_EXPORT vtkAFFiducialReader : public vtkPolyDataAlgorithm
{
public:
  static vtkAFFiducialReader* New();
  vtkTypeMacro(vtkAFFiducialReader, vtkPolyDataAlgorithm);
  /// The pipeline's requests, as the superclass handles them, for the first of ParaView's pieces
  /// (MPI ranks) only, the others holding empty outputs (vtkAFPieces.h); an exception in one (an
  /// allocation that fails, say) becomes an error and empty outputs (afvtk::GuardRequest).
  vtkTypeBool ProcessRequest(vtkInformation* request, vtkInformationVector** inputs,
                             vtkInformationVector* outputs) override;
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// A .csv, .fcsv or .mrk.json file. Default none.
  vtkSetStdStringFromCharMacro(FileName);
  const char* GetFileName() const { return this->FileName.c_str(); }
  ///@}

  ///@{
  /// Express RAS points in LPS (negate x and y). Default on; off keeps them as stored.
  vtkSetMacro(ConvertToLPS, vtkTypeBool);
  vtkGetMacro(ConvertToLPS, vtkTypeBool);
  vtkBooleanMacro(ConvertToLPS, vtkTypeBool);
  ///@}

  /// 1 for names ending in .csv, .fcsv or .json that exist; else 0.
  int CanReadFile(const char* name);

protected:
  vtkAFFiducialReader();
  ~vtkAFFiducialReader() override = default;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;
  vtkTypeBool ConvertToLPS = 1;

private:
  vtkAFFiducialReader(const vtkAFFiducialReader&) = delete;
  void operator=(const vtkAFFiducialReader&) = delete;
};

#endif
