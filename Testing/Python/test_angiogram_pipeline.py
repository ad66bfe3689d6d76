"""The angiogram chain on the phantom's four noisy angiograms, as a user runs it: Angiogram Fiducial
Detection finds and labels the pellets, Angiogram Camera recovers P from them (Known Intrinsics from
the angiogram's metadata), and the recovered P reprojects the pellets at the detection's noise floor
and puts the source within 1 mm of the truth. Then Stereo Triangulation, fed the recovered cameras
through its Cameras input, brings the vessel tree's joints back from picks with 0.3 px noise at 3
and 7 degrees of stereo, within their reported uncertainty; bad camera inputs are refused."""
import numpy as np
from vtkmodules.vtkCommonDataModel import vtkTable

from af_test_support import Checks, captured_messages, labelled_point_source, load_plugin, parse_args
from af_measure import field_matrix

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
VIEWS = ["PA_Left", "PA_Right", "LAT_Left", "LAT_Right"]
SIGMA = 0.3  # px, picking noise of the vessel joints


def recover_cameras(phantom, stereo_angle):
    """{view: Angiogram Camera proxy} from the detected pellets of each angiogram, checked."""
    cameras = {}
    for port, name in enumerate(VIEWS, start=1):
        angiogram = OutputPort(phantom, port)
        image = servermanager.Fetch(phantom, idx=port)
        truth = field_matrix(image.GetFieldData(), "ProjectionMatrix", 3, 4)
        source = np.array([image.GetFieldData().GetArray("SourcePosition").GetComponent(0, c) for c in range(3)])
        detection = AngiogramFiducialDetection(Input=angiogram)
        camera = AngiogramCamera(Input=OutputPort(detection, 2), Markers=OutputPort(detection, 1), Angiogram=angiogram)
        table = servermanager.Fetch(camera)
        if table.GetNumberOfRows() != 1:
            checks.expect(False, "%s: no camera" % name)
            continue
        value = lambda n: np.array([table.GetColumnByName(n).GetComponent(0, c)
                                    for c in range(table.GetColumnByName(n).GetNumberOfComponents())])
        P = value("ProjectionMatrix").reshape(3, 4)
        markers = int(value("Markers")[0])
        error = np.linalg.norm(value("SourcePosition") - source)
        rms = value("RMSResidual")[0]
        # Held-out points inside the head: where the recovered and the true P put them.
        held = np.array([[10.0, 5.0, -20.0], [-40.0, 30.0, 25.0], [35.0, -50.0, 10.0]])
        project = lambda M: (lambda h: h[:, :2] / h[:, 2:])(np.c_[held, np.ones(3)] @ M.T)
        held_error = np.abs(project(P) - project(truth)).max()
        print("%2.0f deg %-9s %d pellets, model %s, reprojection RMS %.3f px, source %.2f mm off, held-out %.3f px"
              % (stereo_angle, name, markers, table.GetColumnByName("CameraModel").GetValue(0), rms, error,
                 held_error))
        checks.expect(markers == 8, "%s: all 8 pellets detected and labelled" % name)
        checks.expect(rms < 0.1, "%s: pellets reprojected at the detection noise floor (%.3f px)" % (name, rms))
        checks.expect(error < 1.0, "%s: source within 1 mm (%.2f)" % (name, error))
        checks.expect(held_error < 0.25, "%s: held-out points within 0.25 px (%.3f)" % (name, held_error))
        cameras[name] = camera
    return cameras


def vessel_joints(phantom):
    """{label: (frame mm, {view: (u, v) true projection})} of the vessel tree's joints."""
    truth = servermanager.Fetch(phantom, idx=5)
    column = truth.GetColumnByName
    joints = {}
    for row in range(truth.GetNumberOfRows()):
        if column("Kind").GetValue(row) == "VesselJoint":
            X = np.array([column(c).GetValue(row) for c in ("FrameX", "FrameY", "FrameZ")])
            uv = {v: np.array([column("u_" + v).GetValue(row), column("v_" + v).GetValue(row)]) for v in VIEWS}
            joints[column("Label").GetValue(row)] = (X, uv)
    return joints


rng = np.random.default_rng(11)
for stereo_angle in (7.0, 3.0):
    phantom = StereotacticPhantom(Modality="CT", SliceDimensions=[64, 64], NumberOfSlices=8, AngiogramNoise=0.02,
                                  StereoAngle=stereo_angle)
    cameras = recover_cameras(phantom, stereo_angle)
    if len(cameras) != 4:
        continue
    joints = vessel_joints(phantom)
    # Picks of the joints in each view (the truth plus picking noise), no camera of their own:
    # the recovered cameras come through the Cameras input.
    for pair in (("PA_Left", "PA_Right"), ("LAT_Left", "LAT_Right")):
        picks = [labelled_point_source({label: (*(uv[view] + rng.normal(0.0, SIGMA, 2)), 0.0)
                                        for label, (X, uv) in joints.items()}) for view in pair]
        tri = StereoTriangulation(Input=picks, Cameras=[cameras[view] for view in pair], PixelNoise=SIGMA)
        poly = servermanager.Fetch(tri)
        pd = poly.GetPointData()
        labels = [pd.GetAbstractArray("Label").GetValue(i) for i in range(poly.GetNumberOfPoints())]
        checks.expect(len(labels) == len(joints), "%s: every joint triangulated (%d of %d)"
                      % (pair[0][:3], len(labels), len(joints)))
        found = np.array([poly.GetPoint(i) for i in range(poly.GetNumberOfPoints())])
        true = np.array([joints[label][0] for label in labels])
        cov = np.array([[pd.GetArray("Covariance").GetComponent(i, c) for c in range(9)]
                        for i in range(len(labels))]).reshape(-1, 3, 3)
        errors = found - true
        # Mahalanobis distance of each error under the reported covariance: chi-square, 3 dof.
        d2 = np.array([e @ np.linalg.solve(c, e) for e, c in zip(errors, cov)])
        depth_sd = np.array([pd.GetArray("DepthUncertainty").GetValue(i) for i in range(len(labels))])
        rms = np.sqrt((errors ** 2).sum(axis=1).mean())
        print("%2.0f deg %s pair: %d joints, 3D error RMS %.2f mm (max %.2f), reported depth sd %.2f mm, "
              "mean squared Mahalanobis distance %.2f (3 expected)"
              % (stereo_angle, pair[0][:3], len(labels), rms, np.abs(errors).max(), depth_sd.mean(), d2.mean()))
        # The cameras' own errors come on top of the picking noise the covariance describes: the
        # errors stay within it (chi-square mean 3) to a factor of two in variance.
        checks.expect(d2.mean() < 6.0, "%s at %g deg: errors within the reported uncertainty (%.2f)"
                      % (pair[0][:3], stereo_angle, d2.mean()))
        checks.expect(rms < (3.5 if stereo_angle == 3.0 else 1.6),
                      "%s at %g deg: RMS 3D error %.2f mm" % (pair[0][:3], stereo_angle, rms))
        Delete(tri)
        for p in picks:
            Delete(p)

    # Bad camera inputs: one camera for two views, a camera without a matrix.
    picks = [labelled_point_source({label: (*uv[view], 0.0) for label, (X, uv) in joints.items()})
             for view in ("PA_Left", "PA_Right")]
    result = {}

    def run(cams):
        tri = StereoTriangulation(Input=picks, Cameras=cams)
        tri.UpdatePipeline()
        result["n"] = servermanager.Fetch(tri).GetNumberOfPoints()
        Delete(tri)

    text = captured_messages(lambda: run([cameras["PA_Left"]]))
    checks.expect("1 camera(s) for 2 views" in text and result["n"] == 0,
                  "one camera for two views is refused: %r" % text[:200])
    empty = TrivialProducer()
    empty.GetClientSideObject().SetOutput(vtkTable())
    text = captured_messages(lambda: run([cameras["PA_Left"], empty]))
    checks.expect("its camera has no \"ProjectionMatrix\"" in text and result["n"] == 0,
                  "a camera without a matrix is refused: %r" % text[:200])
    Delete(empty)
    for p in picks:
        Delete(p)
checks.finish()
