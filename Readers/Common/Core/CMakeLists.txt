# afDicom: what both readers need of a DICOM file before GDCM sees it (the defensive header scan,
# the "DICM" check) and the one rule that trims DICOM string values, free of VTK and ITK.
angiofusion_add_core(afDicom
  SOURCES afDicomScan.cxx afDicomPixelChecks.cxx
  TESTS Testing/TestDicomScan.cxx)
