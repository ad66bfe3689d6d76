#include "afFiducialFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

namespace af
{
namespace
{
void ExpectPoint(const FiducialSet& set, std::size_t i, const std::string& label, double x,
                 double y, double z)
{
  ASSERT_LT(i, set.Points.size());
  EXPECT_EQ(set.Points[i].Label, label);
  EXPECT_EQ(set.Points[i].Position[0], x);
  EXPECT_EQ(set.Points[i].Position[1], y);
  EXPECT_EQ(set.Points[i].Position[2], z);
}

void ExpectError(const FiducialSet& set, const std::string& expected)
{
  EXPECT_FALSE(set.Ok);
  EXPECT_TRUE(set.Points.empty());
  EXPECT_NE(set.Error.find(expected), std::string::npos) << "error: " << set.Error;
}

const char* const SlicerFcsv = "# Markups fiducial file version = 4.11\n"
                               "# CoordinateSystem = RAS\n"
                               "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,"
                               "associatedNodeID\n"
                               "vtkMRMLMarkupsFiducialNode_0,10.5,-20,30,0,0,0,1,1,1,0,AC,,\n"
                               "vtkMRMLMarkupsFiducialNode_1,1,2,3,0,0,0,1,1,1,0,PC,behind AC,\n"
                               "vtkMRMLMarkupsFiducialNode_2,-4,5,-6,0,0,0,1,1,1,0,,,\n";
} // namespace

TEST(FiducialCsv, ReadsAHeaderInAnyColumnOrder)
{
  const auto s = ParseFiducialCsv("z, Label, x, y\n3, A, 1, 2\n-6,B,-4,5.5\n", "points.csv");
  ASSERT_TRUE(s.Ok) << s.Error;
  ASSERT_EQ(s.Points.size(), 2u);
  ExpectPoint(s, 0, "A", 1, 2, 3);
  ExpectPoint(s, 1, "B", -4, 5.5, -6);
  EXPECT_EQ(s.Stored, FiducialCoordinates::LPS);
  EXPECT_EQ(s.Format, "CSV");
}

TEST(FiducialCsv, ReadsFilesWithoutAHeader)
{
  const auto three = ParseFiducialCsv("1,2,3\n4,5,6\n", "xyz.csv");
  ASSERT_TRUE(three.Ok) << three.Error;
  ExpectPoint(three, 0, "F-1", 1, 2, 3);
  ExpectPoint(three, 1, "F-2", 4, 5, 6);
  EXPECT_TRUE(three.Points[0].LabelGenerated);

  const auto labelled = ParseFiducialCsv("target,1,2,3,extra note\nentry,4,5,6\n", "l.csv");
  ASSERT_TRUE(labelled.Ok) << labelled.Error;
  ExpectPoint(labelled, 0, "target", 1, 2, 3);
  ExpectPoint(labelled, 1, "entry", 4, 5, 6);
}

TEST(FiducialCsv, NamesTheCoordinateSystemByColumnsOrComment)
{
  const auto ras = ParseFiducialCsv("label,r,a,s\nA,1,2,3\n", "ras.csv");
  ASSERT_TRUE(ras.Ok) << ras.Error;
  EXPECT_EQ(ras.Stored, FiducialCoordinates::RAS);
  const auto lps = ParseFiducialCsv("label,l,p,s\nA,1,2,3\n", "lps.csv");
  EXPECT_EQ(lps.Stored, FiducialCoordinates::LPS);
  const auto comment =
    ParseFiducialCsv("# CoordinateSystem = RAS\nlabel,x,y,z\nA,1,2,3\n", "c.csv");
  ASSERT_TRUE(comment.Ok) << comment.Error;
  EXPECT_EQ(comment.Stored, FiducialCoordinates::RAS);
  const auto conflicting =
    ParseFiducialCsv("# CoordinateSystem = RAS\nlabel,l,p,s\nA,1,2,3\n", "w.csv");
  ASSERT_TRUE(conflicting.Ok);
  EXPECT_EQ(conflicting.Stored, FiducialCoordinates::LPS);
  EXPECT_EQ(conflicting.Warnings.size(), 1u);
}

TEST(FiducialCsv, HandlesQuotesCommentsBlankLinesAndWindowsLineEnds)
{
  const auto s = ParseFiducialCsv("\xEF\xBB\xBFlabel,x,y,z\r\n# a comment\r\n\r\n\"Target, "
                                  "left\",1,2,3\r\n\"say \"\"hi\"\"\",4,5,6\r\n",
                                  "q.csv");
  ASSERT_TRUE(s.Ok) << s.Error;
  ExpectPoint(s, 0, "Target, left", 1, 2, 3);
  ExpectPoint(s, 1, "say \"hi\"", 4, 5, 6);
}

TEST(FiducialCsv, AHeaderOnlyFileIsEmptyWithAWarning)
{
  const auto s = ParseFiducialCsv("label,x,y,z\n", "empty.csv");
  ASSERT_TRUE(s.Ok);
  EXPECT_TRUE(s.Points.empty());
  EXPECT_EQ(s.Warnings.size(), 1u);
}

TEST(FiducialCsv, RefusesMalformedLinesNamingTheLine)
{
  ExpectError(ParseFiducialCsv("label,x,y,z\nA,1,2,3\nB,1,2\n", "m.csv"), "line 3: 3 fields");
  ExpectError(ParseFiducialCsv("label,x,y,z\nA,1,2,3\nB,1,2,3,4\n", "m.csv"), "line 3: 5 fields");
  ExpectError(ParseFiducialCsv("label,x,y,z\nA,1,abc,3\n", "m.csv"),
              "line 2: column 'y' is 'abc', not a finite number");
  ExpectError(ParseFiducialCsv("label,x,y,z\nA,1,nan,3\n", "m.csv"), "line 2: column 'y'");
  ExpectError(ParseFiducialCsv("label,x,y,z\nA,1,,3\n", "m.csv"), "line 2: column 'y' is ''");
  ExpectError(ParseFiducialCsv("label,x,y,z\nA,1,2,3\n\n# c\nA,4,5,6\n", "m.csv"),
              "line 5: label 'A' repeats the label of line 2");
  ExpectError(ParseFiducialCsv("name,first,second,third\nA,1,2,3\n", "m.csv"),
              "line 1: the first line is neither a header naming columns x, y and z");
  ExpectError(ParseFiducialCsv("a,b\n", "m.csv"), "line 1");
  ExpectError(ParseFiducialCsv("label,x,y,z\n\"open,1,2,3\n", "m.csv"), "line 2: a quoted field");
  ExpectError(ParseFiducialCsv("# CoordinateSystem = IJK\n1,2,3\n", "m.csv"),
              "line 1: CoordinateSystem 'IJK'");
  // A generated label that an explicit one already holds.
  ExpectError(ParseFiducialCsv("label,x,y,z\nF-2,1,2,3\n,4,5,6\n", "m.csv"),
              "label 'F-2' (given to line 3, which has none) repeats the label of line 2");
}

TEST(FiducialFcsv, ReadsSlicerRasAndConvertsToLps)
{
  auto s = ParseFiducialFcsv(SlicerFcsv, "slicer.fcsv");
  ASSERT_TRUE(s.Ok) << s.Error;
  ASSERT_EQ(s.Points.size(), 3u);
  EXPECT_EQ(s.Stored, FiducialCoordinates::RAS);
  ExpectPoint(s, 0, "AC", 10.5, -20, 30);
  ExpectPoint(s, 2, "F-3", -4, 5, -6);
  ConvertFiducialsToLps(s);
  EXPECT_EQ(s.Coordinates, FiducialCoordinates::LPS);
  EXPECT_EQ(s.Stored, FiducialCoordinates::RAS);
  ExpectPoint(s, 0, "AC", -10.5, 20, 30);
  ExpectPoint(s, 2, "F-3", 4, -5, -6);
  ConvertFiducialsToLps(s); // a second conversion changes nothing
  ExpectPoint(s, 0, "AC", -10.5, 20, 30);
}

TEST(FiducialFcsv, KeepsLpsAndReadsTheNumericCodes)
{
  std::string text = SlicerFcsv;
  text.replace(text.find("RAS"), 3, "LPS");
  auto lps = ParseFiducialFcsv(text, "lps.fcsv");
  ASSERT_TRUE(lps.Ok) << lps.Error;
  EXPECT_EQ(lps.Stored, FiducialCoordinates::LPS);
  ConvertFiducialsToLps(lps);
  ExpectPoint(lps, 0, "AC", 10.5, -20, 30);

  text.replace(text.find("LPS"), 3, "0");
  EXPECT_EQ(ParseFiducialFcsv(text, "zero.fcsv").Stored, FiducialCoordinates::RAS);
  text.replace(text.find("= 0"), 3, "= 1");
  EXPECT_EQ(ParseFiducialFcsv(text, "one.fcsv").Stored, FiducialCoordinates::LPS);
}

TEST(FiducialFcsv, WithoutHeaderLinesUsesSlicersDefaultColumnsAndRas)
{
  const auto s = ParseFiducialFcsv("id1,1,2,3,0,0,0,1,1,1,0,Nasion,,\n", "old.fcsv");
  ASSERT_TRUE(s.Ok) << s.Error;
  EXPECT_EQ(s.Stored, FiducialCoordinates::RAS);
  ExpectPoint(s, 0, "Nasion", 1, 2, 3);
}

TEST(FiducialFcsv, FollowsADeclaredColumnOrder)
{
  const auto s =
    ParseFiducialFcsv("# CoordinateSystem = LPS\n# columns = label,z,y,x\nA,3,2,1\n", "order.fcsv");
  ASSERT_TRUE(s.Ok) << s.Error;
  ExpectPoint(s, 0, "A", 1, 2, 3);
}

TEST(FiducialFcsv, RefusesMalformedFilesNamingTheLine)
{
  std::string text = SlicerFcsv;
  ExpectError(ParseFiducialFcsv(text + "vtkMRMLMarkupsFiducialNode_3,1,2\n", "m.fcsv"),
              "line 7: 3 fields");
  ExpectError(ParseFiducialFcsv(text + "n4,1,two,3,0,0,0,1,1,1,0,X,,\n", "m.fcsv"),
              "line 7: column 'y' is 'two'");
  ExpectError(ParseFiducialFcsv(text + "n4,1,2,3,0,0,0,1,1,1,0,AC,,\n", "m.fcsv"),
              "line 7: label 'AC' repeats the label of line 4");
  text.replace(text.find("RAS"), 3, "IJK");
  ExpectError(ParseFiducialFcsv(text, "m.fcsv"), "line 2: CoordinateSystem 'IJK' is not supported");
  ExpectError(ParseFiducialFcsv("# columns = id,a,b,c\nn,1,2,3\n", "m.fcsv"),
              "line 1: the columns line must name x, y and z");
}

TEST(FiducialMarkupsJson, ReadsTheFirstMarkupsControlPoints)
{
  const auto s = ParseFiducialMarkupsJson(R"({
    "@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",
    "markups": [{
      "type": "Fiducial", "coordinateSystem": "RAS", "coordinateUnits": "mm",
      "controlPoints": [
        {"id": "1", "label": "AC", "position": [10.5, -20.0, 30.0], "positionStatus": "defined"},
        {"id": "2", "label": "", "position": [1, 2, 3]},
        {"id": "3", "label": "gone", "positionStatus": "missing"}
      ]}]})",
                                          "points.mrk.json");
  ASSERT_TRUE(s.Ok) << s.Error;
  EXPECT_EQ(s.Stored, FiducialCoordinates::RAS);
  ASSERT_EQ(s.Points.size(), 2u);
  ExpectPoint(s, 0, "AC", 10.5, -20, 30);
  ExpectPoint(s, 1, "F-2", 1, 2, 3);
  EXPECT_EQ(s.Warnings.size(), 1u); // the point without a position
}

TEST(FiducialMarkupsJson, DefaultsToLpsAndMillimetres)
{
  const auto s = ParseFiducialMarkupsJson(
    R"({"markups": [{"controlPoints": [{"label": "A", "position": [1, 2, 3]}]}]})", "d.mrk.json");
  ASSERT_TRUE(s.Ok) << s.Error;
  EXPECT_EQ(s.Stored, FiducialCoordinates::LPS);
  const auto um = ParseFiducialMarkupsJson(
    R"({"markups": [{"coordinateUnits": "um", "controlPoints": [{"position": [1000, 2000, -3000]}]}]})",
    "um.mrk.json");
  ASSERT_TRUE(um.Ok) << um.Error;
  ExpectPoint(um, 0, "F-1", 1, 2, -3);
}

TEST(FiducialMarkupsJson, RefusesMalformedFiles)
{
  ExpectError(ParseFiducialMarkupsJson("{\n  \"markups\": [\n    {,}\n  ]\n}", "m.mrk.json"),
              "line 3: not valid JSON");
  ExpectError(ParseFiducialMarkupsJson(R"({"markups": []})", "m.mrk.json"),
              "non-empty \"markups\"");
  ExpectError(ParseFiducialMarkupsJson(
                R"({"markups": [{"coordinateSystem": "IJK", "controlPoints": []}]})", "m.mrk.json"),
              "coordinateSystem is \"IJK\"");
  ExpectError(
    ParseFiducialMarkupsJson(
      R"({"markups": [{"controlPoints": [{"label": "A", "position": [1, 2]}]}]})", "m.mrk.json"),
    "controlPoints[0].position must be three numbers");
  ExpectError(ParseFiducialMarkupsJson(
                R"({"markups": [{"controlPoints": [{"position": [1, "2", 3]}]}]})", "m.mrk.json"),
              "controlPoints[0].position[1]");
  ExpectError(ParseFiducialMarkupsJson(R"({"markups": [{"controlPoints": [
                {"label": "A", "position": [1, 2, 3]}, {"label": "A", "position": [4, 5, 6]}]}]})",
                                       "m.mrk.json"),
              "label 'A' repeats the label of point 1");
  ExpectError(ParseFiducialMarkupsJson(
                R"({"markups": [{"coordinateUnits": "in", "controlPoints": []}]})", "m.mrk.json"),
              "coordinateUnits");
}

TEST(FiducialMarkupsJson, RefusesANumberBeyondADoubleInsteadOfAborting)
{
  ExpectError(ParseFiducialMarkupsJson(
                R"({"markups": [{"controlPoints": [{"label": "A", "position": [1e999, 2, 3]}]}]})",
                "m.mrk.json"),
              "too large for a double");
}

TEST(FiducialFile, ChoosesTheParserByName)
{
  EXPECT_EQ(FiducialFormatFromName("a/b.FCSV"), FiducialFormat::Fcsv);
  EXPECT_EQ(FiducialFormatFromName("a/b.mrk.json"), FiducialFormat::MarkupsJson);
  EXPECT_EQ(FiducialFormatFromName("a/b.csv"), FiducialFormat::Csv);
  EXPECT_EQ(FiducialFormatFromName("a/b.vtk"), FiducialFormat::Unknown);

  const std::string path = testing::TempDir() + "af_fiducials_slicer.csv";
  {
    std::ofstream out(path);
    out << SlicerFcsv;
  }
  const auto s = ReadFiducialFile(path); // a .fcsv renamed .csv is still read as one
  std::remove(path.c_str());
  ASSERT_TRUE(s.Ok) << s.Error;
  EXPECT_EQ(s.Format, "FCSV");
  EXPECT_EQ(s.Points.size(), 3u);
  ExpectError(ReadFiducialFile("/nonexistent/points.csv"), "cannot open");
}
} // namespace af
