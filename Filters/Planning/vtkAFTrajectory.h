/**
 * @class vtkAFTrajectory
 * @brief A probe trajectory in frame coordinates: the path as a tube, its length, its Leksell
 * arc and ring angles, its closest approach to the vessels (the closest points marked), and its
 * projection into every calibrated angiogram.
 *
 * Entry and target: the properties Entry and Target (frame mm), or, when port 0 ("Points") is
 * connected, its points labelled "Entry" and "Target" (a "Label" string point array, as Stereo
 * Triangulation writes), else its first two points (entry, then target).
 *
 * Vessels (port 1, optional): centrelines as a vtkPolyData of lines (optional point array "Radius",
 * mm), the Stereotactic Phantom's Truth table (its "VesselSegment" rows), or a vessel volume
 * (vtkImageData: voxels whose chosen scalars lie within VesselRange are vessel; its boundary is
 * the iso-surface of that indicator, so distances are good to about half a voxel).
 *
 * Cameras (port 2, optional, repeatable): Angiogram Camera outputs or angiograms with their
 * "ProjectionMatrix". A straight path projects to a straight segment: its end points, and those of
 * the closest approach, are listed per camera.
 *
 * Angles: Leksell's arc and ring (degrees, 90/90 a vertical path from above) for the frame's
 * axes (X to the patient's left, Y anterior, Z inferior) and the ArcMounting.
 *
 * Outputs: 0 the path as a tube of ProbeRadius (field data: "Length", "ArcAngle", "RingAngle",
 * "Clearance", "CentrelineDistance"); 1 the closest approach (two points, "OnPath" and
 * "OnVessel", and the line between them); 2 the projections (vtkTable); 3 a summary (vtkTable).
 * Clearance is the distance from the path's axis to the vessel wall; subtract ProbeRadius for the
 * probe's own margin (the summary lists both).
 *
 * @warning Entry and target at the same point, non-finite points, a point set without two points,
 * a target outside the vessel volume, and a camera without a projection matrix are errors with
 * empty outputs.
 * @sa afTrajectory.h, vtkAFStereoCursor
 */
#ifndef vtkAFTrajectory_h
#define vtkAFTrajectory_h

#include "AngioFusionPlanningModule.h"

#include "vtkAFAlgorithm.h"

class ANGIOFUSIONPLANNING_EXPORT vtkAFTrajectory : public vtkAFAlgorithm
{
public:
  static vtkAFTrajectory* New();
  vtkTypeMacro(vtkAFTrajectory, vtkAFAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Entry and target, frame mm (used when no point set is connected).
  vtkSetVector3Macro(Entry, double);
  vtkGetVector3Macro(Entry, double);
  vtkSetVector3Macro(Target, double);
  vtkGetVector3Macro(Target, double);
  ///@}

  enum ArcMountingType
  {
    LATERAL_RIGHT = 0, ///< Leksell's standard
    LATERAL_LEFT = 1,
    ANTERIOR = 2,
    POSTERIOR = 3
  };

  ///@{
  /// Where the arc is mounted on the frame, for the arc and ring angles (afTrajectory.h): default
  /// LATERAL_RIGHT.
  vtkSetClampMacro(ArcMounting, int, LATERAL_RIGHT, POSTERIOR);
  vtkGetMacro(ArcMounting, int);
  ///@}

  ///@{
  /// The probe's radius (mm, default 1) and the tube's sides (default 16).
  vtkSetMacro(ProbeRadius, double);
  vtkGetMacro(ProbeRadius, double);
  vtkSetClampMacro(TubeSides, int, 3, 256);
  vtkGetMacro(TubeSides, int);
  ///@}

  ///@{
  /// A vessel volume's vessel values, inclusive (default 5.5 6.5: the phantom's TissueLabel for
  /// vessels); the array is the one chosen with SetInputArrayToProcess, else the active scalars.
  vtkSetVector2Macro(VesselRange, double);
  vtkGetVector2Macro(VesselRange, double);
  ///@}


protected:
  vtkAFTrajectory();
  ~vtkAFTrajectory() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int FillOutputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Entry[3] = { 0.0, 0.0, 100.0 };
  double Target[3] = { 0.0, 0.0, 0.0 };
  double ProbeRadius = 1.0;
  int ArcMounting = LATERAL_RIGHT;
  int TubeSides = 16;
  double VesselRange[2] = { 5.5, 6.5 };

private:
  vtkAFTrajectory(const vtkAFTrajectory&) = delete;
  void operator=(const vtkAFTrajectory&) = delete;
};

#endif
