#include "afFrameModel.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace af
{
namespace
{
std::string PhantomJson()
{
  FrameModel model;
  std::string error;
  EXPECT_TRUE(GetEmbeddedFrameModel("AngioFusionPhantom", model, error)) << error;
  return model.Json;
}

// Parse the phantom model after an edit of its JSON; returns the error ("" when it parses).
template <class Edit>
std::string ErrorAfter(Edit edit)
{
  nlohmann::json doc = nlohmann::json::parse(PhantomJson());
  edit(doc);
  FrameModel model;
  std::string error;
  return ParseFrameModel(doc.dump(), model, error) ? "" : error;
}
} // namespace

TEST(FrameModel, PhantomModelIsBuiltInAndComplete)
{
  const auto names = EmbeddedFrameModelNames();
  ASSERT_FALSE(names.empty());
  FrameModel model;
  std::string error;
  ASSERT_TRUE(GetEmbeddedFrameModel("AngioFusionPhantom", model, error)) << error;
  EXPECT_EQ(model.Localizers.size(), 5u);
  EXPECT_EQ(model.Pellets.size(), 16u);
  int ct = 0, mr = 0, pa = 0;
  for (const auto& loc : model.Localizers)
  {
    ct += loc.UsedBy("CT");
    mr += loc.UsedBy("MR");
  }
  for (const auto& p : model.Pellets)
  {
    pa += p.View == "PA";
  }
  EXPECT_EQ(ct, 3);
  EXPECT_EQ(mr, 5);
  EXPECT_EQ(pa, 8);
}

TEST(FrameModel, UnknownNameAndMissingFileGiveClearErrors)
{
  FrameModel model;
  std::string error;
  EXPECT_FALSE(GetEmbeddedFrameModel("NoSuchFrame", model, error));
  EXPECT_NE(error.find("NoSuchFrame"), std::string::npos);
  EXPECT_FALSE(ReadFrameModelFile("/nonexistent/frame.json", model, error));
  EXPECT_NE(error.find("cannot open"), std::string::npos);
}

TEST(FrameModel, MalformedDocumentsAreRejectedWithWhatToFix)
{
  FrameModel model;
  std::string error;
  EXPECT_FALSE(ParseFrameModel("{ not json", model, error));
  EXPECT_NE(error.find("invalid frame model"), std::string::npos);

  EXPECT_NE(ErrorAfter([](auto& d) { d["format"] = "other"; }).find("format"), std::string::npos);
  EXPECT_NE(ErrorAfter([](auto& d) { d["units"] = "cm"; }).find("units"), std::string::npos);
  EXPECT_NE(ErrorAfter([](auto& d) { d["localizers"][0]["rods"]["diagonal"][1][2] = 0.0; })
              .find("diagonal"),
            std::string::npos);
  EXPECT_NE(
    ErrorAfter([](auto& d) { d["localizers"][1]["rods"]["second"][1][0] = 90.0; }).find("parallel"),
    std::string::npos);
  EXPECT_NE(ErrorAfter([](auto& d) { d["localizers"][0]["rod_diameter_mm"] = -3.0; })
              .find("rod_diameter_mm"),
            std::string::npos);
  EXPECT_NE(
    ErrorAfter([](auto& d) { d["localizers"][0]["modalities"] = { "PET" }; }).find("modality"),
    std::string::npos);
  EXPECT_NE(ErrorAfter([](auto& d) { d["pellets"][1]["label"] = d["pellets"][0]["label"]; })
              .find("used twice"),
            std::string::npos);
  EXPECT_NE(ErrorAfter(
              [](auto& d) {
                d["pellets"][0]["position"] = { 1, 2 };
              })
              .find("position"),
            std::string::npos);
  EXPECT_NE(ErrorAfter([](auto& d) { d["pellets"][0]["view"] = "AP"; }).find("view"),
            std::string::npos);
  EXPECT_NE(ErrorAfter(
              [](auto& d)
              {
                d["localizers"] = nlohmann::json::array();
                d["pellets"] = nlohmann::json::array();
              })
              .find("neither"),
            std::string::npos);
}

TEST(FrameModel, CoincidentParallelRodsAreRejected)
{
  const std::string error = ErrorAfter(
    [](auto& d)
    {
      auto& rods = d["localizers"][0]["rods"];
      rods["second"] = rods["first"];
      rods["diagonal"][1] = rods["first"][1];
    });
  EXPECT_NE(error.find("coincide"), std::string::npos) << error;
}
} // namespace af
