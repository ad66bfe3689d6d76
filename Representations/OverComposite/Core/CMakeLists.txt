# afOverComposite: the "Over Composite" representation's own geometry (the pyramid of what a view
# camera sees in front of its near clipping plane) and its interactive frames' sampling.
angiofusion_add_core(afOverComposite
  SOURCES afNearClip.cxx afFrameBudget.cxx
  PUBLIC afRendering
  TESTS Testing/TestNearClip.cxx Testing/TestFrameBudget.cxx)
