#include "afAngiogramMetadata.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

namespace af
{
namespace
{
AngiogramMetadataResult Parse(const std::string& text)
{
  return ParseAngiogramSidecar(text, "angio.png.json");
}

// A projection in the project's convention: K [R | t], R a proper rotation.
const std::array<double, 12> Normalised = { 2500,  0,      255.5, 191625, 0, 2500,
                                            255.5, 191625, 0,     0,      1, 750 };
} // namespace

TEST(AngiogramSidecar, ReadsEveryKeyInItsUnits)
{
  const auto r = Parse(R"({
    "format": "angiofusion-angiogram-sidecar", "version": 1,
    "pixel_spacing_mm": [0.3, 0.4], "source_to_detector_mm": 1100, "source_to_patient_mm": 800,
    "primary_angle_deg": -30.5, "secondary_angle_deg": 15, "view_name": "LAO30",
    "modality": "XA", "image_size_px": [1024, 768], "description": "left carotid",
    "projection_matrix": [2500, 0, 255.5, 191625, 0, 2500, 255.5, 191625, 0, 0, 1, 750] })");
  ASSERT_TRUE(r.Ok) << r.Error;
  EXPECT_TRUE(r.Warnings.empty());
  const AngiogramMetadata& m = r.Metadata;
  ASSERT_TRUE(m.PixelSpacing);
  EXPECT_EQ((*m.PixelSpacing)[0], 0.3);
  EXPECT_EQ((*m.PixelSpacing)[1], 0.4);
  EXPECT_EQ(m.PixelSpacingSource, "sidecar");
  EXPECT_EQ(*m.SourceToDetector, 1100);
  EXPECT_EQ(*m.SourceToPatient, 800);
  EXPECT_EQ(*m.PrimaryAngle, -30.5);
  EXPECT_EQ(*m.SecondaryAngle, 15);
  EXPECT_EQ(*m.ViewName, "LAO30");
  EXPECT_EQ(*m.Modality, "XA");
  EXPECT_EQ((*m.ImageSize)[0], 1024);
  EXPECT_EQ((*m.ImageSize)[1], 768);
  EXPECT_EQ(*m.ProjectionMatrix, Normalised);
  EXPECT_EQ(m.Source, "sidecar");
}

TEST(AngiogramSidecar, EveryKeyIsOptional)
{
  const auto r = Parse("{}");
  ASSERT_TRUE(r.Ok) << r.Error;
  EXPECT_FALSE(r.Metadata.PixelSpacing || r.Metadata.SourceToDetector ||
               r.Metadata.ProjectionMatrix);
}

TEST(AngiogramSidecar, AcceptsIsotropicSpacingAndNestedRows)
{
  const auto r = Parse(R"({"pixel_spacing_mm": 0.2,
    "projection_matrix": [[2500, 0, 255.5, 191625], [0, 2500, 255.5, 191625], [0, 0, 1, 750]]})");
  ASSERT_TRUE(r.Ok) << r.Error;
  EXPECT_EQ((*r.Metadata.PixelSpacing)[0], 0.2);
  EXPECT_EQ((*r.Metadata.PixelSpacing)[1], 0.2);
  EXPECT_EQ(*r.Metadata.ProjectionMatrix, Normalised);
}

TEST(AngiogramSidecar, NormalisesAScaledProjectionAndSaysSo)
{
  std::string text = R"({"projection_matrix": [)";
  for (int i = 0; i < 12; ++i)
  {
    text += (i ? ", " : "") + std::to_string(-3.0 * Normalised[i]);
  }
  const auto r = Parse(text + "]}");
  ASSERT_TRUE(r.Ok) << r.Error;
  ASSERT_EQ(r.Warnings.size(), 1u);
  EXPECT_NE(r.Warnings[0].find("scaled"), std::string::npos);
  for (int i = 0; i < 12; ++i)
  {
    EXPECT_NEAR((*r.Metadata.ProjectionMatrix)[i], Normalised[i], 1e-9 * 2e5) << i;
  }
}

TEST(AngiogramSidecar, PassesANormalisedProjectionThroughBitForBit)
{
  // A rotated camera whose entries are not round numbers.
  const double c = std::cos(0.3), s = std::sin(0.3);
  const std::array<double, 12> P = { 2500 * c, 0,      2500 * s, 191625.125, 0, 2500,
                                     255.5,    191625, -s,       0,          c, 750.0625 };
  AngiogramMetadata m;
  m.ProjectionMatrix = P;
  const auto r = Parse(WriteAngiogramSidecar(m));
  ASSERT_TRUE(r.Ok) << r.Error;
  EXPECT_TRUE(r.Warnings.empty());
  EXPECT_EQ(*r.Metadata.ProjectionMatrix, P);
}

TEST(AngiogramSidecar, WrittenSidecarReadsBackIdentical)
{
  AngiogramMetadata m;
  m.PixelSpacing = std::array<double, 2>{ 0.1 + 0.2, 1.0 / 3.0 };
  m.SourceToDetector = 1000.0 / 7.0;
  m.SourceToPatient = 100.0 / 7.0;
  m.PrimaryAngle = -0.1;
  m.SecondaryAngle = 1e-17;
  m.ViewName = "PA_Left";
  m.Modality = "XA";
  m.ImageSize = std::array<int, 2>{ 512, 480 };
  m.ProjectionMatrix = Normalised;
  const auto r = Parse(WriteAngiogramSidecar(m));
  ASSERT_TRUE(r.Ok) << r.Error;
  EXPECT_EQ(*r.Metadata.PixelSpacing, *m.PixelSpacing);
  EXPECT_EQ(*r.Metadata.SourceToDetector, *m.SourceToDetector);
  EXPECT_EQ(*r.Metadata.SourceToPatient, *m.SourceToPatient);
  EXPECT_EQ(*r.Metadata.PrimaryAngle, *m.PrimaryAngle);
  EXPECT_EQ(*r.Metadata.SecondaryAngle, *m.SecondaryAngle);
  EXPECT_EQ(*r.Metadata.ViewName, *m.ViewName);
  EXPECT_EQ(*r.Metadata.ImageSize, *m.ImageSize);
  EXPECT_EQ(*r.Metadata.ProjectionMatrix, *m.ProjectionMatrix);
}

TEST(AngiogramSidecar, RefusesMalformedJsonNamingTheLine)
{
  const auto r = Parse("{\n  \"pixel_spacing_mm\": [0.3, 0.3],\n  \"source_to_detector_mm\": ,\n}");
  ASSERT_FALSE(r.Ok);
  EXPECT_NE(r.Error.find("not valid JSON at line 3"), std::string::npos) << r.Error;
  EXPECT_NE(r.Error.find("angio.png.json"), std::string::npos) << r.Error;
}

TEST(AngiogramSidecar, RefusesANumberBeyondADoubleInsteadOfAborting)
{
  // The parser throws a range error for 1e999, not a syntax error: it once escaped the reader.
  for (const char* text : { R"({"source_to_detector_mm": 1e999})", R"({"pixel_spacing_mm": [-1e999, 0.3]})",
                            R"({"projection_matrix": [[1e400, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 1]]})" })
  {
    const auto r = Parse(text);
    ASSERT_FALSE(r.Ok) << text;
    EXPECT_NE(r.Error.find("too large for a double"), std::string::npos) << r.Error;
    EXPECT_NE(r.Error.find("angio.png.json"), std::string::npos) << r.Error;
  }
}

TEST(AngiogramSidecar, RefusesBadValuesNamingTheKey)
{
  const std::pair<const char*, const char*> cases[] = {
    { R"([1, 2])", "one JSON object" },
    { R"({"pixel_spacing_mm": [0.3, 0]})", "pixel_spacing_mm[1]" },
    { R"({"pixel_spacing_mm": [-0.3, 0.3]})", "must be positive" },
    { R"({"pixel_spacing_mm": [0.3, 0.3, 0.3]})", "[du, dv]" },
    { R"({"pixel_spacing_mm": "0.3"})", "[du, dv]" },
    { R"({"source_to_detector_mm": 0})", "source_to_detector_mm" },
    { R"({"source_to_patient_mm": "far"})", "source_to_patient_mm" },
    { R"({"primary_angle_deg": 720})", "between -360 and 360" },
    { R"({"secondary_angle_deg": null})", "secondary_angle_deg" },
    { R"({"view_name": 3})", "view_name" },
    { R"({"image_size_px": [512.5, 512]})", "image_size_px" },
    { R"({"projection_matrix": [1, 2, 3]})", "has 3 entries" },
    { R"({"projection_matrix": [[1, 0, 0, 0], [0, 1, 0], [0, 0, 1, 0]]})", "three rows of four" },
    { R"({"projection_matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0, 1]})", "singular" },
    { R"({"projection_matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, "1", 1]})", "projection_matrix[10]" },
    { R"({"format": "something-else"})", "format" },
  };
  for (const auto& [text, expected] : cases)
  {
    const auto r = Parse(text);
    EXPECT_FALSE(r.Ok) << text;
    EXPECT_NE(r.Error.find(expected), std::string::npos) << text << " -> " << r.Error;
  }
}

TEST(AngiogramSidecar, WarnsOfUnknownKeysAndImpossibleDistances)
{
  const auto r = Parse(R"({"pixel_spacing": [0.3, 0.3], "source_to_detector_mm": 800,
                           "source_to_patient_mm": 900})");
  ASSERT_TRUE(r.Ok) << r.Error;
  ASSERT_EQ(r.Warnings.size(), 2u);
  EXPECT_NE(r.Warnings[0].find("'pixel_spacing'"), std::string::npos);
  EXPECT_NE(r.Warnings[1].find("not shorter"), std::string::npos);
}

TEST(AngiogramSidecar, IsLookedForBesideTheImageWithAndWithoutItsExtension)
{
  const auto c = AngiogramSidecarCandidates("/data/run.1/angio.png");
  ASSERT_EQ(c.size(), 2u);
  EXPECT_EQ(c[0], "/data/run.1/angio.png.json");
  EXPECT_EQ(c[1], "/data/run.1/angio.json");
  EXPECT_EQ(AngiogramSidecarCandidates("/data/run.1/angio").size(), 1u);
  EXPECT_EQ(AngiogramSidecarCandidates("/data/run.1/.hidden").size(), 1u);
}

TEST(AngiogramSidecar, MissingFileSaysSo)
{
  const auto r = ReadAngiogramSidecar("/nonexistent/angio.json");
  EXPECT_FALSE(r.Ok);
  EXPECT_NE(r.Error.find("cannot open"), std::string::npos);
}

TEST(DicomAngiogramMetadata, ReadsTagsWithSpacingAlongTheImageAxes)
{
  DicomAngiogramTags t;
  t.ImagerPixelSpacing = "0.2\\0.3"; // row spacing (dv) \ column spacing (du)
  t.PixelSpacing = "0.15\\0.15";
  t.SourceToDetector = " 1200 ";
  t.SourceToPatient = "785.5";
  t.PrimaryAngle = "-29.9";
  t.SecondaryAngle = "12";
  t.Modality = "XA";
  t.ViewPosition = "AP";
  const auto r = AngiogramMetadataFromDicom(t, "xa.dcm");
  ASSERT_TRUE(r.Ok);
  EXPECT_TRUE(r.InvalidFields.empty());
  EXPECT_EQ((*r.Metadata.PixelSpacing)[0], 0.3);
  EXPECT_EQ((*r.Metadata.PixelSpacing)[1], 0.2);
  EXPECT_EQ(r.Metadata.PixelSpacingSource, "ImagerPixelSpacing");
  EXPECT_EQ(*r.Metadata.SourceToDetector, 1200);
  EXPECT_EQ(*r.Metadata.SourceToPatient, 785.5);
  EXPECT_EQ(*r.Metadata.PrimaryAngle, -29.9);
  EXPECT_EQ(*r.Metadata.SecondaryAngle, 12);
  EXPECT_EQ(*r.Metadata.ViewName, "AP");
  EXPECT_EQ(r.Metadata.Source, "DICOM");
}

TEST(DicomAngiogramMetadata, FallsBackToPixelSpacingAndKnowsWhatIsAbsent)
{
  DicomAngiogramTags t;
  t.PixelSpacing = "0.15\\0.25";
  const auto r = AngiogramMetadataFromDicom(t, "dx.dcm");
  EXPECT_EQ((*r.Metadata.PixelSpacing)[0], 0.25);
  EXPECT_EQ(r.Metadata.PixelSpacingSource, "PixelSpacing");
  EXPECT_FALSE(r.Metadata.SourceToDetector || r.Metadata.SourceToPatient ||
               r.Metadata.PrimaryAngle || r.Metadata.SecondaryAngle || r.Metadata.Modality);
  const auto none = AngiogramMetadataFromDicom(DicomAngiogramTags(), "bare.dcm");
  EXPECT_FALSE(none.Metadata.PixelSpacing);
}

TEST(DicomAngiogramMetadata, InvalidValuesFailUnlessTheSidecarReplacesThem)
{
  DicomAngiogramTags t;
  t.ImagerPixelSpacing = "0\\0.3";
  t.SourceToDetector = "abc";
  const auto header = AngiogramMetadataFromDicom(t, "xa.dcm");
  ASSERT_EQ(header.InvalidFields.size(), 2u);

  const auto alone = CombineAngiogramMetadata(header, nullptr);
  EXPECT_FALSE(alone.Ok);
  EXPECT_NE(alone.Error.find("ImagerPixelSpacing (0018,1164)"), std::string::npos) << alone.Error;
  EXPECT_NE(alone.Error.find("positive"), std::string::npos) << alone.Error;

  const auto partial = Parse(R"({"pixel_spacing_mm": [0.3, 0.3]})");
  const auto half = CombineAngiogramMetadata(header, &partial);
  EXPECT_FALSE(half.Ok);
  EXPECT_NE(half.Error.find("DistanceSourceToDetector"), std::string::npos) << half.Error;

  const auto full = Parse(R"({"pixel_spacing_mm": [0.3, 0.3], "source_to_detector_mm": 1000})");
  const auto fixed = CombineAngiogramMetadata(header, &full);
  ASSERT_TRUE(fixed.Ok) << fixed.Error;
  EXPECT_EQ(fixed.Warnings.size(), 2u);
  EXPECT_EQ(*fixed.Metadata.SourceToDetector, 1000);
}

TEST(DicomAngiogramMetadata, TheSidecarWinsAndTheSourceSaysBoth)
{
  DicomAngiogramTags t;
  t.ImagerPixelSpacing = "0.2\\0.2";
  t.SourceToDetector = "1200";
  t.PrimaryAngle = "10";
  t.Modality = "XA";
  const auto header = AngiogramMetadataFromDicom(t, "xa.dcm");
  const auto sidecar = Parse(R"({"source_to_detector_mm": 1100, "projection_matrix": [2500, 0,
    255.5, 191625, 0, 2500, 255.5, 191625, 0, 0, 1, 750]})");
  const auto r = CombineAngiogramMetadata(header, &sidecar);
  ASSERT_TRUE(r.Ok) << r.Error;
  EXPECT_EQ(*r.Metadata.SourceToDetector, 1100);
  EXPECT_EQ((*r.Metadata.PixelSpacing)[0], 0.2);
  EXPECT_EQ(r.Metadata.PixelSpacingSource, "ImagerPixelSpacing");
  EXPECT_EQ(*r.Metadata.PrimaryAngle, 10);
  EXPECT_TRUE(r.Metadata.ProjectionMatrix);
  EXPECT_EQ(r.Metadata.Source, "DICOM+sidecar");

  AngiogramMetadataResult nothing;
  nothing.Metadata.Source = "none";
  EXPECT_EQ(CombineAngiogramMetadata(nothing, &sidecar).Metadata.Source, "sidecar");
  EXPECT_EQ(CombineAngiogramMetadata(nothing, nullptr).Metadata.Source, "none");
}

TEST(DicomAngiogramMetadata, AMalformedSidecarFailsTheCombination)
{
  const auto header = AngiogramMetadataFromDicom(DicomAngiogramTags(), "xa.dcm");
  const auto sidecar = Parse("{ not json");
  const auto r = CombineAngiogramMetadata(header, &sidecar);
  EXPECT_FALSE(r.Ok);
  EXPECT_NE(r.Error.find("not valid JSON"), std::string::npos);
}

TEST(DicomDecimals, ParsesBackslashSeparatedNumbersAndRefusesText)
{
  std::vector<double> v;
  ASSERT_TRUE(ParseDicomDecimals("0.3\\ 0.25 ", v));
  ASSERT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], 0.25);
  EXPECT_TRUE(ParseDicomDecimals("1e3", v));
  EXPECT_EQ(v[0], 1000);
  EXPECT_FALSE(ParseDicomDecimals("", v));
  EXPECT_FALSE(ParseDicomDecimals("0.3\\", v));
  EXPECT_FALSE(ParseDicomDecimals("0.3mm", v));
  EXPECT_FALSE(ParseDicomDecimals("nan", v));
  EXPECT_FALSE(ParseDicomDecimals("1e999", v));
}
} // namespace af
