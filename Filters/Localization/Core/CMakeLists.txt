# afLocalization: rod-section detection and N-localizer frame localisation (thesis 2.3.2).
angiofusion_add_core(afLocalization
  SOURCES
    afFrameAcceptance.cxx
    afFrameGrid.cxx
    afFrameLocalization.cxx
    afLocalizationInputs.cxx
    afLocalizationReport.cxx
    afLocalizerAssignment.cxx
    afLocalizerTracks.cxx
    afRodDetection.cxx
  PUBLIC afCommon afRegistration
  TESTS
    Testing/TestFrameAcceptance.cxx
    Testing/TestFrameGrid.cxx
    Testing/TestFrameLocalization.cxx
    Testing/TestFrameLocalizationVolume.cxx
    Testing/TestLocalizationInputs.cxx
    Testing/TestLocalizationReport.cxx
    Testing/TestRodDetection.cxx
  # The phantom core simulates the CT volumes the rods are found in.
  TEST_LIBRARIES afPhantom)
