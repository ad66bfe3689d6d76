// Test helper: the phantom's frame model, read once per call.
#pragma once

#include "afFrameModel.h"

#include <gtest/gtest.h>

namespace af::testing
{
inline FrameModel PhantomFrame()
{
  FrameModel model;
  std::string error;
  EXPECT_TRUE(GetEmbeddedFrameModel("AngioFusionPhantom", model, error)) << error;
  return model;
}
} // namespace af::testing
