// Material tables from the flat lists a filter's properties hold: five (or six) numbers a
// material with colours clamped, a one-variable table spanning its materials whatever their
// order and pure at its ends, a two-variable table spanning both the centres and the data.
#include "afMaterialClassification.h"

#include <gtest/gtest.h>

#include <vector>

TEST(MaterialList, FiveNumbersMakeAMaterialTheColourClampedATrailingPartLeftOut)
{
  const std::vector<af::Material> m =
    af::MaterialsFromList({ -1000, 0.5, -0.2, 1.7, 0.01, 40, 1, 0.25, 0, 0.3, 7, 7 });
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].Value, -1000.0);
  EXPECT_EQ(m[0].Colour[0], 0.5f);
  EXPECT_EQ(m[0].Colour[1], 0.0f);
  EXPECT_EQ(m[0].Colour[2], 1.0f);
  EXPECT_EQ(m[0].Opacity, 0.01f);
  EXPECT_EQ(m[1].Value, 40.0);
  EXPECT_EQ(m[1].Colour[1], 0.25f);
  EXPECT_EQ(m[1].Opacity, 0.3f);

  const std::vector<af::Material2> m2 =
    af::Materials2FromList({ 10, 200, 2, 0.5, -1, 0.4, 100, 120, 0.8, 0.4, 0.3, 0.01, 1 });
  ASSERT_EQ(m2.size(), 2u);
  EXPECT_EQ(m2[0].Value[0], 10.0);
  EXPECT_EQ(m2[0].Value[1], 200.0);
  EXPECT_EQ(m2[0].Colour[0], 1.0f);
  EXPECT_EQ(m2[0].Colour[2], 0.0f);
  EXPECT_EQ(m2[0].Opacity, 0.4f);
  EXPECT_EQ(m2[1].Value[1], 120.0);
}

TEST(MaterialTable, SpansItsMaterialsWhateverTheirOrderAndIsPureAtItsEnds)
{
  // Listed out of order: the table runs from the lowest value to the highest, its first entry is
  // the lowest material, its last the highest.
  const std::vector<af::Material> m =
    af::MaterialsFromList({ 40, 0.8, 0.2, 0.1, 0.01, 1000, 1, 1, 1, 0.3, -1000, 0, 0, 0, 0.5 });
  af::TransferTable t;
  std::string error;
  ASSERT_TRUE(af::MaterialTableOverMaterials(m, 101, t, error)) << error;
  EXPECT_EQ(t.Minimum, -1000.0);
  EXPECT_EQ(t.Maximum, 1000.0);
  ASSERT_EQ(t.Entries(), 101);
  EXPECT_EQ(t.Opacity.front(), 0.5f);
  EXPECT_EQ(t.Colour[0], 0.0f);
  EXPECT_EQ(t.Opacity.back(), 0.3f);
  EXPECT_EQ(t.Colour[3 * 100], 1.0f);
  // One material has no range to span.
  EXPECT_FALSE(
    af::MaterialTableOverMaterials(af::MaterialsFromList({ 40, 1, 0, 0, 0.1 }), 101, t, error));
  EXPECT_NE(error.find("two or more materials"), std::string::npos);
}

TEST(MaterialTable2, SpansTheCentresAndTheDataOfBothVariables)
{
  // The first variable's data reach beyond the centres on both sides, the second's lie inside
  // them but for the centres sharing one second value: each side takes the wider of the two.
  const std::vector<af::Material2> m =
    af::Materials2FromList({ 0, 50, 0, 0, 0, 0.1, 100, 50, 1, 1, 1, 0.2, 50, 80, 1, 0, 0, 0.3 });
  const double data[2][2] = { { -20.0, 130.0 }, { 60.0, 70.0 } };
  af::TransferTable2 t;
  std::string error;
  ASSERT_TRUE(af::MaterialTable2OverData(m, data, 16, t, error)) << error;
  EXPECT_EQ(t.Minimum[0], -20.0);
  EXPECT_EQ(t.Maximum[0], 130.0);
  EXPECT_EQ(t.Minimum[1], 50.0);
  EXPECT_EQ(t.Maximum[1], 80.0);
  EXPECT_EQ(t.Entries, 16);
  // Centres on one value of the second variable: the data give it its range.
  const std::vector<af::Material2> row =
    af::Materials2FromList({ 0, 50, 0, 0, 0, 0.1, 100, 50, 1, 1, 1, 0.2 });
  ASSERT_TRUE(af::MaterialTable2OverData(row, data, 16, t, error)) << error;
  EXPECT_EQ(t.Minimum[1], 50.0);
  EXPECT_EQ(t.Maximum[1], 70.0);
}
