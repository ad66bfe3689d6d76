#include "afLocalizationReport.h"

#include <cmath>
#include <map>
#include <sstream>

namespace af
{
std::vector<SectionReport> ReportSections(const std::vector<RodPoint>& points,
                                          const FrameModel& model,
                                          const FrameLocalizationResult& result,
                                          double collinearityTolerance)
{
  const Mat4& frameFromScanner = result.FrameFromScanner;
  std::vector<SectionReport> reports(points.size());
  for (const NSection& s : result.Sections)
  {
    const FrameLocalizer& l = model.Localizers[s.Localizer];
    const double gate = 0.5 * l.RodDiameter + collinearityTolerance;
    std::ostringstream why;
    why.setf(std::ios::fixed);
    why.precision(2);
    if (s.OffRod)
    {
      why << "off its rod: a parallel-rod section " << s.RodDistance
          << " mm from its rod, more than " << gate << " mm (radius + collinearity tolerance)";
    }
    else if (s.Outlier)
    {
      why << "outlier: diagonal residual " << s.Residual << " mm";
    }
    for (int r = 0; r < 3; ++r)
    {
      SectionReport& report = reports[s.Points[r]];
      report.Used = s.Used;
      report.Excluded = why.str();
      if (r == 1)
      {
        report.Residual = s.Residual;
        report.Model = s.Frame;
        continue;
      }
      // A parallel-rod section: its model position is the nearest point of its rod.
      const Vec3 p = TransformPoint(frameFromScanner, points[s.Points[r]].Scanner);
      const Vec3 u = (l.Rods[r].End - l.Rods[r].Start).normalized();
      const Vec3 d = p - l.Rods[r].Start;
      report.Residual = (d - d.dot(u) * u).norm();
      report.Model = l.Rods[r].Start + d.dot(u) * u;
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i)
  {
    SectionReport& report = reports[i];
    report.Frame = TransformPoint(frameFromScanner, points[i].Scanner);
    report.Localizer = result.PointLocalizer[i];
    report.Rod = report.Localizer >= 0 ? result.PointRod[i] : -1;
    if (report.Localizer < 0)
    {
      report.Excluded = "not assigned to a localizer";
    }
  }
  return reports;
}

std::vector<int> OffRodPerSlice(const FrameLocalizationResult& result)
{
  std::map<int, int> offRodBySlice;
  for (const NSection& s : result.Sections)
  {
    offRodBySlice[s.Slice] += s.OffRod ? 1 : 0;
  }
  std::vector<int> counts;
  for (const SliceLocalization& s : result.Slices)
  {
    counts.push_back(offRodBySlice[s.Slice]);
  }
  return counts;
}

std::string LocalizationSummary(const FrameModel& model, const std::string& modality,
                                const SectionSource& source, const std::vector<int>& localizers,
                                const FrameLocalizationResult& result, bool rigid)
{
  std::ostringstream info;
  info.setf(std::ios::fixed);
  info.precision(3);
  info << "Frame \"" << model.Name << "\", " << modality << ", "
       << (source.Picked
             ? "picked sections"
             : "threshold " + std::to_string(source.Threshold) + " (" + source.Rule + ")")
       << "\n"
       << result.SectionsUsed << " N sections used in " << result.SlicesUsed << " slices ("
       << result.Outliers << " outliers, " << result.OffRod << " off their rods):";
  for (int l : localizers)
  {
    info << " " << model.Localizers[l].Name << " " << result.SectionsPerLocalizer[l] << "/"
         << result.ExpectedPerLocalizer[l];
  }
  info << " (sections found / slices that clearly cut the localizer)";
  info << "\nresidual RMS " << result.RmsResidual << " mm (max " << result.MaxResidual
       << "), parallel rods " << result.RodRms << " mm";
  if (!rigid)
  {
    info << ", scale " << result.Scale;
  }
  for (const std::string& w : result.Warnings)
  {
    info << "\nwarning: " << w;
  }
  return info.str();
}
} // namespace af
