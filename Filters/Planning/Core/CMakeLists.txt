# afPlanning: probe trajectories in frame coordinates (closest approach to vessels, length, arc and
# ring angles).
angiofusion_add_core(afPlanning
  SOURCES afTrajectory.cxx
  PUBLIC afCommon
  TESTS Testing/TestTrajectory.cxx)
