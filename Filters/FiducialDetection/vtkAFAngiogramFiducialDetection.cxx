#include "vtkAFAngiogramFiducialDetection.h"

#include "afFiducialDetection.h"
#include "afFieldNames.h"
#include "vtkAFAngiogramPixels.h"
#include "vtkAFCommon.h"
#include "vtkAFPieces.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

vtkStandardNewMacro(vtkAFAngiogramFiducialDetection);

vtkAFProcessRequestMacro(vtkAFAngiogramFiducialDetection);

namespace
{
std::string StringField(vtkDataObject* data, const char* name)
{
  auto* a =
    data ? vtkStringArray::SafeDownCast(data->GetFieldData()->GetAbstractArray(name)) : nullptr;
  return a && a->GetNumberOfValues() > 0 ? a->GetValue(0) : std::string();
}

std::string Joined(const std::vector<std::string>& words, const char* separator)
{
  std::string out;
  for (const std::string& w : words)
  {
    out += (out.empty() ? "" : separator) + w;
  }
  return out;
}

constexpr const char* Label = "Angiogram Fiducial Detection";

/// The frame model, the view and the view's pellets.
struct ViewPellets
{
  af::FrameModel Model;
  std::string View;
  std::vector<af::FramePellet> Pellets;
  double Diameter = 0.0; ///< the largest pellet's, mm
};

/// The frame model (by name, from a file, or the angiogram's own field data for "Automatic"), the
/// view (the angiogram's "ViewDirection" for "Automatic") and its pellets; "" or what to fix.
std::string ReadViewPellets(vtkImageData* image, const std::string& modelName,
                            const std::string& modelFile, const std::string& viewName,
                            ViewPellets& out)
{
  af::FrameModel& model = out.Model;
  std::string error;
  if (modelName == "Automatic")
  {
    const std::string json = StringField(image, "FrameModel");
    if (json.empty())
    {
      return "the angiogram names no frame model (field data \"FrameModel\"); choose the frame "
             "model by name or from a file";
    }
    if (!af::ParseFrameModel(json, model, error))
    {
      return "the angiogram's frame model is invalid: " + error;
    }
  }
  else if ((modelName == "File" && !af::ReadFrameModelFile(modelFile, model, error)) ||
           (modelName != "File" && !af::GetEmbeddedFrameModel(modelName, model, error)))
  {
    return error;
  }
  if (model.Pellets.empty())
  {
    return "frame model \"" + model.Name +
      "\" has no pellets (no DSA marker plates); choose a frame model with pellets, such as "
      "AngioFusionPhantom, or a File that lists them";
  }
  const std::vector<std::string> views = af::ViewsOfModel(model);
  const bool automaticView = viewName == "Automatic";
  out.View = automaticView ? StringField(image, "ViewDirection") : viewName;
  if (automaticView && out.View.empty())
  {
    return "the angiogram names no view (field data \"ViewDirection\"); set View to one of the "
           "model's views: " +
      Joined(views, ", ");
  }
  out.Pellets = af::PelletsOfView(model, out.View);
  if (out.Pellets.empty())
  {
    return "frame model \"" + model.Name + "\" has no pellets for view \"" + out.View +
      "\"; set View to one of its views: " + Joined(views, ", ");
  }
  for (const af::FramePellet& p : out.Pellets)
  {
    out.Diameter = std::max(out.Diameter, p.Diameter);
  }
  return "";
}

/// The pellets' expected size in pixels: PelletDiameterRange when given, else the pellets'
/// diameter through the pixel spacing (PixelSpacing, or the angiogram's field data) and the
/// magnification range. `source` names where the scale came from; "" or what to fix.
std::string SetPelletScale(vtkImageData* image, const double diameters[2], double pixelSpacing,
                           const double magnification[2], const ViewPellets& vp,
                           af::FiducialDetectionParams& params, std::string& source)
{
  if (diameters[0] != 0 || diameters[1] != 0)
  {
    params.Detection.MinimumDiameter = diameters[0];
    params.Detection.MaximumDiameter = diameters[1];
    if (vp.Diameter > 0)
    {
      params.Matching.MinimumPixelsPerMm = diameters[0] / vp.Diameter;
      params.Matching.MaximumPixelsPerMm = diameters[1] / vp.Diameter;
    }
    source = "PelletDiameterRange";
    return "";
  }
  double spacing = pixelSpacing;
  source = "PixelSpacing";
  for (const char* name : { "ImagerPixelSpacing", "PixelSpacing" })
  {
    const std::vector<double> s = afvtk::FieldValues(image, name);
    if (!(spacing > 0) && !s.empty() && s[0] > 0)
    {
      spacing = s.size() > 1 && s[1] > 0 ? 0.5 * (s[0] + s[1]) : s[0];
      source = std::string("field data ") + name;
    }
  }
  if (!(spacing > 0) || !std::isfinite(spacing))
  {
    return "the pixel spacing is unknown (no field data \"ImagerPixelSpacing\" or "
           "\"PixelSpacing\"); set PixelSpacing (mm) or PelletDiameterRange (px)";
  }
  if (!(vp.Diameter > 0))
  {
    return "the model's pellets for view \"" + vp.View +
      "\" have no diameter; set PelletDiameterRange (px)";
  }
  af::SetExpectedScale(vp.Diameter, spacing, magnification[0], magnification[1], params);
  return "";
}

/// The orientation prior that breaks ties between symmetric labellings, and its name for the
/// summary; "" or what to fix. `warning` says when the view convention does not apply.
std::string ChooseOrientationPrior(int prior, bool mirroredImage, vtkImageData* image,
                                   const ViewPellets& vp, af::FiducialDetectionParams& params,
                                   std::string& name, std::string& warning)
{
  name = "none";
  if (prior == vtkAFAngiogramFiducialDetection::VIEW_CONVENTION)
  {
    af::Mat3 frameFromPatient;
    if (af::NominalFrameFromPatient(vp.Model, frameFromPatient))
    {
      params.Matching.Prior = af::ViewConventionPrior(vp.View, frameFromPatient);
      if (mirroredImage)
      {
        params.Matching.Prior.ImageRight = -params.Matching.Prior.ImageRight;
      }
    }
    if (params.Matching.Prior.Valid)
    {
      name = mirroredImage ? "view convention, mirrored" : "view convention";
    }
    else
    {
      warning = "no view convention for view \"" + vp.View + "\" of frame model \"" +
        vp.Model.Name +
        "\" (its axes name no patient directions, or the view is not PA or LAT); symmetric "
        "labellings are told apart by the residual only";
    }
    return "";
  }
  if (prior == vtkAFAngiogramFiducialDetection::INPUT_PROJECTION_MATRIX)
  {
    const std::vector<double> values = afvtk::FieldValues(image, af::field::ProjectionMatrix);
    if (values.size() == 12)
    {
      af::Vec3 centre = af::Vec3::Zero();
      for (const af::FramePellet& p : vp.Pellets)
      {
        centre += p.Position / static_cast<double>(vp.Pellets.size());
      }
      af::Mat34 nominal;
      for (int i = 0; i < 12; ++i)
      {
        nominal(i / 4, i % 4) = values[i];
      }
      params.Matching.Prior = af::OrientationOf(nominal, centre);
    }
    if (!params.Matching.Prior.Valid)
    {
      return "OrientationPrior is Input Projection Matrix but the angiogram has no valid "
             "12-component field data \"ProjectionMatrix\"; choose the View Convention prior or "
             "add the nominal projection";
    }
    name = "input projection matrix";
  }
  return "";
}

/// Port 0: every blob, strongest first, with its label (empty when unmatched) and measures.
void WriteBlobs(const af::FiducialDetectionResult& result,
                const std::vector<af::FramePellet>& pellets, vtkPolyData* output)
{
  const std::vector<af::Blob>& blobs = result.Detection.Blobs;
  const af::PelletMatchingResult& match = result.Matching;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkCellArray> verts;
  vtkNew<vtkStringArray> labels;
  labels->SetName("Label");
  vtkNew<vtkIntArray> matched;
  matched->SetName("Matched");
  vtkNew<vtkDoubleArray> confidence, residual, cnr, roundness, diameter, response, framePosition;
  confidence->SetName("Confidence");
  residual->SetName("Residual");
  cnr->SetName("ContrastToNoise");
  roundness->SetName("Roundness");
  diameter->SetName("Diameter");
  response->SetName("Response");
  framePosition->SetName("FramePosition");
  framePosition->SetNumberOfComponents(3);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 0; b < blobs.size(); ++b)
  {
    const af::Blob& blob = blobs[b];
    verts->InsertNextCell(1);
    verts->InsertCellPoint(points->InsertNextPoint(blob.Position.x(), blob.Position.y(), 0.0));
    const int p = match.PelletOfBlob[b];
    labels->InsertNextValue(p >= 0 ? pellets[p].Label : "");
    matched->InsertNextValue(p >= 0 ? 1 : 0);
    confidence->InsertNextValue(blob.Confidence);
    residual->InsertNextValue(match.ResidualOfBlob[b]);
    cnr->InsertNextValue(blob.ContrastToNoise);
    roundness->InsertNextValue(blob.Roundness);
    diameter->InsertNextValue(blob.Diameter);
    response->InsertNextValue(blob.Response);
    const double X[3] = { p >= 0 ? pellets[p].Position.x() : nan,
                          p >= 0 ? pellets[p].Position.y() : nan,
                          p >= 0 ? pellets[p].Position.z() : nan };
    framePosition->InsertNextTuple(X);
  }
  output->SetPoints(points);
  output->SetVerts(verts);
  vtkPointData* pd = output->GetPointData();
  for (vtkAbstractArray* a : std::initializer_list<vtkAbstractArray*>{
         labels, matched, confidence, residual, cnr, roundness, diameter, response, framePosition })
  {
    pd->AddArray(a);
  }
}

/// The input's field data and the verification: the DLT fitted to the matches, its residuals,
/// the view, the polarity, the pellets not found (`missing`) and the model.
void WriteVerification(vtkImageData* image, const af::FiducialDetectionResult& result,
                       const ViewPellets& vp, vtkFieldData* fd, std::vector<std::string>& missing)
{
  const af::PelletMatchingResult& match = result.Matching;
  fd->DeepCopy(image->GetFieldData());
  afvtk::AddMatrix(fd, "DetectionProjectionMatrix", match.P);
  const double mirrored = match.Mirrored ? 1.0 : 0.0;
  const double count = match.Matched, equallyGood = match.EquallyGood;
  afvtk::AddValues(fd, "DetectionRMSResidual", &match.RmsResidual, 1);
  afvtk::AddValues(fd, "DetectionMaxResidual", &match.MaxResidual, 1);
  afvtk::AddValues(fd, "DetectionMatched", &count, 1);
  afvtk::AddValues(fd, "DetectionMirrored", &mirrored, 1);
  afvtk::AddValues(fd, "DetectionEquallyGood", &equallyGood, 1);
  afvtk::AddString(fd, "DetectionView", vp.View);
  const bool bright = result.Detection.Polarity == af::BlobPolarity::Bright;
  afvtk::AddString(fd, "DetectionPolarity", bright ? "Bright" : "Dark");
  missing.clear();
  for (std::size_t i = 0; i < vp.Pellets.size(); ++i)
  {
    if (match.BlobOfPellet[i] < 0)
    {
      missing.push_back(vp.Pellets[i].Label);
    }
  }
  afvtk::AddString(fd, "MissingPellets", Joined(missing, ","));
  afvtk::AddString(fd, "DetectionWarnings", Joined(match.Warnings, "\n"));
  afvtk::AddString(fd, "FrameModelName", vp.Model.Name);
  afvtk::AddString(fd, "FrameModel", vp.Model.Json);
}

/// Ports 1 and 2: the matched pellets alone, in pixels and in frame mm, one label each (the
/// markers Angiogram Camera pairs by label), with the verification's field data `fd`.
void WriteMatchedPellets(const af::FiducialDetectionResult& result,
                         const std::vector<af::FramePellet>& pellets, vtkFieldData* fd,
                         vtkPolyData* pelletsOut, vtkPolyData* modelOut)
{
  const std::vector<af::Blob>& blobs = result.Detection.Blobs;
  const af::PelletMatchingResult& match = result.Matching;
  vtkNew<vtkPoints> pixelPoints, framePoints;
  pixelPoints->SetDataTypeToDouble();
  framePoints->SetDataTypeToDouble();
  vtkNew<vtkCellArray> pixelVerts, frameVerts;
  vtkNew<vtkStringArray> pixelLabels, frameLabels;
  pixelLabels->SetName("Label");
  frameLabels->SetName("Label");
  vtkNew<vtkDoubleArray> pixelResidual, frameResidual, pixelConfidence;
  pixelResidual->SetName("Residual");
  frameResidual->SetName("Residual");
  pixelConfidence->SetName("Confidence");
  for (std::size_t i = 0; i < pellets.size(); ++i)
  {
    const int b = match.BlobOfPellet[i];
    if (b < 0)
    {
      continue;
    }
    pixelVerts->InsertNextCell(1);
    pixelVerts->InsertCellPoint(
      pixelPoints->InsertNextPoint(blobs[b].Position.x(), blobs[b].Position.y(), 0.0));
    frameVerts->InsertNextCell(1);
    frameVerts->InsertCellPoint(framePoints->InsertNextPoint(pellets[i].Position.data()));
    pixelLabels->InsertNextValue(pellets[i].Label);
    frameLabels->InsertNextValue(pellets[i].Label);
    pixelResidual->InsertNextValue(match.ResidualOfBlob[b]);
    frameResidual->InsertNextValue(match.ResidualOfBlob[b]);
    pixelConfidence->InsertNextValue(blobs[b].Confidence);
  }
  pelletsOut->SetPoints(pixelPoints);
  pelletsOut->SetVerts(pixelVerts);
  pelletsOut->GetPointData()->AddArray(pixelLabels);
  pelletsOut->GetPointData()->AddArray(pixelResidual);
  pelletsOut->GetPointData()->AddArray(pixelConfidence);
  modelOut->SetPoints(framePoints);
  modelOut->SetVerts(frameVerts);
  modelOut->GetPointData()->AddArray(frameLabels);
  modelOut->GetPointData()->AddArray(frameResidual);
  pelletsOut->GetFieldData()->ShallowCopy(fd);
  modelOut->GetFieldData()->ShallowCopy(fd);
}

/// The summary for the GUI (DetectionInfo).
std::string Summary(const af::FiducialDetectionResult& result, const ViewPellets& vp,
                    const af::FiducialDetectionParams& params, const std::string& scaleSource,
                    const std::string& priorName, const std::vector<std::string>& missing)
{
  const af::PelletMatchingResult& match = result.Matching;
  const bool bright = result.Detection.Polarity == af::BlobPolarity::Bright;
  std::ostringstream info;
  info.setf(std::ios::fixed);
  info.precision(3);
  info << "Frame \"" << vp.Model.Name << "\", view " << vp.View << ": " << match.Matched << " of "
       << vp.Pellets.size() << " pellets matched among " << result.Detection.Blobs.size()
       << " blobs (" << (bright ? "bright" : "dark") << ", " << params.Detection.MinimumDiameter
       << " to " << params.Detection.MaximumDiameter << " px from " << scaleSource << ")\n"
       << "DLT residual RMS " << match.RmsResidual << " px, max " << match.MaxResidual << " px"
       << (match.Mirrored ? ", mirrored image" : "") << "\n"
       << match.EquallyGood << " labelling(s) fit equally well; orientation prior: " << priorName;
  if (!missing.empty())
  {
    info << "\nnot found: " << Joined(missing, ", ");
  }
  for (const std::string& w : match.Warnings)
  {
    info << "\nnote: " << w;
  }
  return info.str();
}
} // namespace

vtkAFAngiogramFiducialDetection::vtkAFAngiogramFiducialDetection()
{
  afvtk::UseThreadedBackend();
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(3);
}

void vtkAFAngiogramFiducialDetection::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FrameModel: " << this->FrameModel << "\n"
     << indent << "FrameModelFile: " << this->FrameModelFile << "\n"
     << indent << "View: " << this->View << "\n"
     << indent << "Polarity: " << this->Polarity << "\n"
     << indent << "PixelSpacing: " << this->PixelSpacing << " mm\n"
     << indent << "MagnificationRange: " << this->MagnificationRange[0] << " "
     << this->MagnificationRange[1] << "\n"
     << indent << "PelletDiameterRange: " << this->PelletDiameterRange[0] << " "
     << this->PelletDiameterRange[1] << " px\n"
     << indent << "MinimumContrastToNoise: " << this->MinimumContrastToNoise << "\n"
     << indent << "MatchTolerance: " << this->MatchTolerance << " px\n"
     << indent << "MaximumCandidates: " << this->MaximumCandidates << "\n"
     << indent << "OrientationPrior: " << this->OrientationPrior << "\n"
     << indent << "MirroredImage: " << this->MirroredImage << "\n";
}

int vtkAFAngiogramFiducialDetection::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkImageData");
  return 1;
}

int vtkAFAngiogramFiducialDetection::RequestData(vtkInformation*, vtkInformationVector** inputs,
                                                 vtkInformationVector* outputs)
{
  vtkPolyData* output = vtkPolyData::GetData(outputs, 0);
  vtkPolyData* pelletsOut = vtkPolyData::GetData(outputs, 1);
  vtkPolyData* modelOut = vtkPolyData::GetData(outputs, 2);
  output->Initialize();
  pelletsOut->Initialize();
  modelOut->Initialize();
  this->DetectionInfo.clear();

  // Check the properties.
  const double* mag = this->MagnificationRange;
  const double* diameters = this->PelletDiameterRange;
  const bool givenDiameters = diameters[0] != 0 || diameters[1] != 0;
  if (!(mag[0] > 0 && mag[1] >= mag[0] && std::isfinite(mag[1])) ||
      (givenDiameters &&
       !(diameters[0] > 0 && diameters[1] >= diameters[0] && std::isfinite(diameters[1]))) ||
      !(this->PixelSpacing >= 0 && std::isfinite(this->PixelSpacing)) ||
      !(this->MinimumContrastToNoise >= 0 && std::isfinite(this->MinimumContrastToNoise)) ||
      !(this->MatchTolerance > 0 && std::isfinite(this->MatchTolerance)))
  {
    vtkAFErrorMacro(Label,
                    "MagnificationRange needs 0 < min <= max, PelletDiameterRange 0 0 (from the "
                    "model) or 0 < min <= max px, PixelSpacing 0 (from the field data) or positive "
                    "mm, MinimumContrastToNoise >= 0 and MatchTolerance > 0 px");
    return 0;
  }

  // Read the angiogram, the frame model and the view's pellets, and set the detection's scale
  // and orientation prior.
  vtkImageData* image = vtkImageData::GetData(inputs[0]);
  std::vector<float> pixels;
  int dims[2] = { 0, 0 };
  ViewPellets vp;
  af::FiducialDetectionParams params;
  std::string scaleSource, priorName, priorWarning;
  std::string problem = afvtk::ReadAngiogramPixels(image, this->GetInputArrayToProcess(0, inputs),
                                                   "Unsubtracted", pixels, dims[0], dims[1]);
  if (problem.empty())
  {
    problem = ReadViewPellets(image, this->FrameModel, this->FrameModelFile, this->View, vp);
  }
  if (problem.empty())
  {
    problem = SetPelletScale(image, diameters, this->PixelSpacing, mag, vp, params, scaleSource);
  }
  if (problem.empty())
  {
    params.Detection.Polarity = static_cast<af::BlobPolarity>(this->Polarity);
    params.Detection.MinimumContrastToNoise = this->MinimumContrastToNoise;
    params.Matching.MatchTolerance = this->MatchTolerance;
    params.Matching.HypothesisTolerance = std::max(5.0, 2.5 * this->MatchTolerance);
    params.Matching.MaximumCandidates = this->MaximumCandidates;
    problem = ChooseOrientationPrior(this->OrientationPrior, this->MirroredImage != 0, image, vp,
                                     params, priorName, priorWarning);
  }
  if (!problem.empty())
  {
    vtkAFErrorMacro(Label, problem);
    return 0;
  }
  if (!priorWarning.empty())
  {
    vtkAFWarningMacro(Label, priorWarning);
  }
  this->UpdateProgress(0.1);

  // Detect and label.
  af::FiducialDetectionResult result;
  if (!af::DetectFiducials(af::ImageView{ pixels.data(), dims[0], dims[1] }, vp.Pellets, params,
                           result, problem))
  {
    vtkAFErrorMacro(Label, problem);
    return 0;
  }
  for (const std::string& w : result.Matching.Warnings)
  {
    // Expected for symmetric frames with a prior: reported in the info and the field data.
    if (!result.Matching.PriorDecided)
    {
      vtkAFWarningMacro(Label, w);
    }
  }
  this->UpdateProgress(0.9);

  // The outputs and the summary.
  std::vector<std::string> missing;
  WriteBlobs(result, vp.Pellets, output);
  WriteVerification(image, result, vp, output->GetFieldData(), missing);
  WriteMatchedPellets(result, vp.Pellets, output->GetFieldData(), pelletsOut, modelOut);
  this->DetectionInfo = Summary(result, vp, params, scaleSource, priorName, missing);
  this->UpdateProgress(1.0);
  return 1;
}
