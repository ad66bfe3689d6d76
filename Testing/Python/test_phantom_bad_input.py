"""Nonsensical phantom properties give a clear error naming the property, empty outputs and no
crash, from pvpython, and the source recovers once the property is fixed."""
from af_test_support import Checks, captured_messages, load_plugin, parse_args

from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()

small = dict(SliceDimensions=[48, 48], PixelSpacing=[5.0, 5.0], NumberOfSlices=8, SliceSpacing=16.0,
             SliceThickness=16.0, AngiogramDimensions=[64, 64], DetectorPixelSpacing=3.2,
             DetectorSubsamples=1)
cases = [
    ("PixelSpacing", dict(PixelSpacing=[0.0, 1.0])),
    ("PixelSpacing", dict(PixelSpacing=[1.0, -1.0])),
    ("PixelSpacing", dict(PixelSpacing=[float("nan"), 1.0])),
    ("SliceSpacing", dict(SliceSpacing=0.0)),
    ("SliceThickness", dict(SliceThickness=-2.0)),
    ("GantryTilt", dict(GantryTilt=45.5)),
    ("GantryTilt", dict(GantryTilt=-90.0)),
    ("axial", dict(GantryTilt=10.0, SliceOrientation="Sagittal")),
    ("SliceDimensions", dict(SliceDimensions=[0, 256])),
    ("NumberOfSlices", dict(NumberOfSlices=0)),
    ("AngiogramDimensions", dict(AngiogramDimensions=[0, 0])),
    ("DetectorPixelSpacing", dict(DetectorPixelSpacing=-0.4)),
    ("SourceToIsocenterDistance", dict(SourceToIsocenterDistance=20.0)),
    ("SourceToDetectorDistance", dict(SourceToDetectorDistance=760.0)),
    ("StereoAngle", dict(StereoAngle=float("inf"))),
    ("PartialVolumeSamples", dict(PartialVolumeSamples=0)),
    ("NoiseStandardDeviation", dict(NoiseStandardDeviation=-5.0)),
]
for expected, change in cases:
    phantom = StereotacticPhantom(**small)
    for key, value in change.items():
        setattr(phantom, key, value)
    text = captured_messages(lambda: phantom.UpdatePipeline())
    checks.expect(expected in text, "%s: the error names %s; got %r" % (change, expected, text[:300]))
    checks.expect(phantom.GetDataInformation(0).GetNumberOfPoints() == 0, "%s: the volume is empty" % change)
    checks.expect(phantom.GetDataInformation(1).GetNumberOfPoints() == 0, "%s: no angiograms" % change)
    Delete(phantom)

# A valid run, an invalid change (no stale output), then the fix.
phantom = StereotacticPhantom(**small)
phantom.UpdatePipeline()
checks.expect(phantom.GetDataInformation(0).GetNumberOfPoints() == 48 * 48 * 8, "a valid run fills the volume")
phantom.GantryTilt = 60.0
captured_messages(lambda: phantom.UpdatePipeline())
checks.expect(phantom.GetDataInformation(0).GetNumberOfPoints() == 0, "an invalid change leaves no stale volume")
phantom.GantryTilt = 5.0
text = captured_messages(lambda: phantom.UpdatePipeline())
checks.expect("ERR" not in text and "rror" not in text, "the fixed source runs cleanly; got %r" % text[:200])
checks.expect(phantom.GetDataInformation(0).GetNumberOfPoints() == 48 * 48 * 8, "the fixed source fills the volume")

checks.finish()
