// The table the renderings classify with, from ParaView's colour and opacity maps: their range,
// and a range that is empty or not finite (ParaView rescales its maps to the data's range, which
// is infinite where voxels are) refused with a message that says which and what to do.
#include "vtkAFTransferTable.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>

#include <gtest/gtest.h>

#include <limits>

TEST(TransferTable, TakesTheMapsRangeAndNamesAnEmptyOrInfiniteOne)
{
  vtkNew<vtkColorTransferFunction> colours;
  colours->AddRGBPoint(-1000.0, 0.0, 0.0, 0.0);
  colours->AddRGBPoint(2000.0, 1.0, 0.5, 0.0);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(-1000.0, 0.0);
  opacity->AddPoint(2000.0, 0.4);
  const double unused[2] = { 0.0, 1.0 };
  af::TransferTable table;
  EXPECT_EQ(afvtk::MakeTransferTable(colours, opacity, unused, 301, 1.0, table), "");
  EXPECT_EQ(table.Minimum, -1000.0);
  EXPECT_EQ(table.Maximum, 2000.0);
  ASSERT_EQ(table.Entries(), 301);
  EXPECT_NEAR(table.Opacity[150], 0.2, 1e-6); // 500 HU, halfway up the ramp
  EXPECT_NEAR(table.Colour[3 * 300], 1.0, 1e-6);

  vtkNew<vtkColorTransferFunction> infinite;
  infinite->AddRGBPoint(-1000.0, 0.0, 0.0, 0.0);
  infinite->AddRGBPoint(std::numeric_limits<double>::infinity(), 1.0, 1.0, 1.0);
  const std::string notFinite = afvtk::MakeTransferTable(infinite, opacity, unused, 64, 1.0, table);
  EXPECT_NE(notFinite.find("not finite"), std::string::npos) << notFinite;
  EXPECT_NE(notFinite.find("custom, finite range"), std::string::npos) << notFinite;

  vtkNew<vtkColorTransferFunction> flat;
  flat->AddRGBPoint(40.0, 1.0, 1.0, 1.0);
  const std::string empty = afvtk::MakeTransferTable(flat, opacity, unused, 64, 1.0, table);
  EXPECT_NE(empty.find("empty scalar range"), std::string::npos) << empty;
}
