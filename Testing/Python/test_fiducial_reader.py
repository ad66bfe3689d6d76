"""The Fiducial Reader reads CSV, 3D Slicer .fcsv and .mrk.json files into labelled vertices,
converts RAS to LPS unless told not to (so that the same points in either system register with
zero error), and refuses malformed files with the line that is wrong."""
import json
import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, load_plugin, made_with_messages, parse_args

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
work = tempfile.mkdtemp(prefix="af_fiducials_")

# Four points in LPS mm, written in each format (RAS files hold them with x and y negated).
LABELS = ["AC", "PC", "Target", "Entry"]
LPS = np.array([[1.5, -22.0, 3.0], [0.5, 4.0, -1.0], [-20.25, 10.0, 35.0], [-45.0, -30.0, 80.0]])
RAS = LPS * [-1, -1, 1]


def write(name, text):
    path = os.path.join(work, name)
    with open(path, "w") as f:
        f.write(text)
    return path


def fcsv(points, system):
    lines = ["# Markups fiducial file version = 4.11", "# CoordinateSystem = %s" % system,
             "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID"]
    for i, (label, p) in enumerate(zip(LABELS, points)):
        lines.append("vtkMRMLMarkupsFiducialNode_%d,%r,%r,%r,0,0,0,1,1,1,0,%s,,vtkMRMLScalarVolumeNode1"
                     % (i, p[0], p[1], p[2], label))
    return "\n".join(lines) + "\n"


def markups(points, system):
    return json.dumps({"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/"
                                  "Resources/Schema/markups-schema-v1.0.3.json#",
                       "markups": [{"type": "Fiducial", "coordinateSystem": system, "coordinateUnits": "mm",
                                    "controlPoints": [{"id": str(i + 1), "label": label, "position": list(p),
                                                       "positionStatus": "defined"}
                                                      for i, (label, p) in enumerate(zip(LABELS, points))]}]},
                      indent=2)


def csv(points, header="label,x,y,z"):
    rows = [header] if header else []
    rows += ["%s,%r,%r,%r" % (label, p[0], p[1], p[2]) for label, p in zip(LABELS, points)]
    return "\n".join(rows) + "\n"


def read(path, **properties):
    return made_with_messages(FiducialReader, FileName=path, **properties)


def contents(data):
    points = vtk_to_numpy(data.GetPoints().GetData()) if data.GetPoints() else np.zeros((0, 3))
    labels = data.GetPointData().GetAbstractArray("Label")
    return points, [labels.GetValue(i) for i in range(labels.GetNumberOfValues())] if labels else []


def field(data, name):
    array = data.GetFieldData().GetAbstractArray(name)
    return array.GetValue(0) if array else None


files = {
    "LPS CSV": (write("lps.csv", csv(LPS)), "LPS", "CSV"),
    "LPS CSV without header": (write("plain.csv", csv(LPS, header=None)), "LPS", "CSV"),
    "RAS CSV (r,a,s columns)": (write("ras.csv", csv(RAS, header="label,r,a,s")), "RAS", "CSV"),
    "RAS fcsv": (write("points.fcsv", fcsv(RAS, "RAS")), "RAS", "FCSV"),
    "RAS fcsv, code 0": (write("points0.fcsv", fcsv(RAS, "0")), "RAS", "FCSV"),
    "LPS fcsv": (write("lps.fcsv", fcsv(LPS, "LPS")), "LPS", "FCSV"),
    "RAS mrk.json": (write("points.mrk.json", markups(RAS, "RAS")), "RAS", "MarkupsJSON"),
    "LPS mrk.json": (write("lps.mrk.json", markups(LPS, "LPS")), "LPS", "MarkupsJSON"),
}
for name, (path, stored, fmt) in files.items():
    reader, data, messages = read(path)
    points, labels = contents(data)
    checks.expect(labels == LABELS, "%s: labels %s" % (name, labels))
    checks.expect(points.shape == LPS.shape and np.abs(points - LPS).max() < 1e-12,
                  "%s: points in LPS by default\n%s" % (name, points))
    checks.expect(data.GetNumberOfVerts() == 4 and data.GetNumberOfCells() == 4, "%s: one vertex per point" % name)
    checks.expect(field(data, "CoordinateSystem") == "LPS" and field(data, "StoredCoordinateSystem") == stored,
                  "%s: coordinate systems LPS (stored %s)" % (name, stored))
    checks.expect(field(data, "FiducialFormat") == fmt, "%s: format %s" % (name, field(data, "FiducialFormat")))
    checks.expect(not messages.strip(), "%s: no messages (%r)" % (name, messages[:200]))
    # Kept as stored.
    reader.ConvertToLPS = 0
    reader.UpdatePipeline()
    data = servermanager.Fetch(reader)
    points, labels = contents(data)
    expected = RAS if stored == "RAS" else LPS
    checks.expect(np.abs(points - expected).max() < 1e-12 and field(data, "CoordinateSystem") == stored,
                  "%s: ConvertToLPS off keeps the stored %s coordinates" % (name, stored))
    Delete(reader)

# File > Open picks the reader for a .fcsv.
opened = OpenDataFile(files["RAS fcsv"][0])
checks.expect(opened is not None and opened.GetXMLLabel() == "Fiducial Reader", "File > Open reads .fcsv with it")
Delete(opened)

# A file without labels gets F-1, F-2, ...; the points register to their LPS twins with zero error.
unlabelled = write("unlabelled.csv", "\n".join("%r,%r,%r" % tuple(p) for p in LPS) + "\n")
reader, data, messages = read(unlabelled)
checks.expect(contents(data)[1] == ["F-1", "F-2", "F-3", "F-4"], "missing labels become F-n: %s" % contents(data)[1])
Delete(reader)
moving = FiducialReader(FileName=files["RAS fcsv"][0])
fixed = FiducialReader(FileName=files["LPS mrk.json"][0])
registration = LandmarkRegistration(Input=moving, Fixed=fixed)
registration.UpdatePipeline()
fre = servermanager.Fetch(registration).GetFieldData().GetArray("FRE")
checks.expect(fre is not None and fre.GetValue(0) < 1e-9,
              "a RAS .fcsv registers to the same points in a LPS .mrk.json with FRE %s" % (fre.GetValue(0) if fre else None))
Delete(registration)
Delete(moving)
Delete(fixed)

# Malformed files: each names its line (or JSON path), and the output is empty.
good_fcsv = fcsv(RAS, "RAS")
document = json.loads(markups(RAS, "RAS"))
document["markups"][0]["controlPoints"][1]["position"] = [1.0, 2.0]
short_position = json.dumps(document)
cases = [
    (write("missing.csv", "label,x,y,z\nA,1,2,3\nB,4,5\n"), "line 3: 3 fields"),
    (write("number.csv", "label,x,y,z\nA,1,2,3\nB,4,five,6\n"), "line 3: column 'y' is 'five'"),
    (write("duplicate.csv", "label,x,y,z\nA,1,2,3\nB,4,5,6\nA,7,8,9\n"), "line 4: label 'A' repeats the label of line 2"),
    (write("noheader.csv", "name,first,second,third\nA,1,2,3\n"), "line 1: the first line is neither a header"),
    (write("short.fcsv", good_fcsv + "vtkMRMLMarkupsFiducialNode_9,1,2\n"), "line 8: 3 fields"),
    (write("number.fcsv", good_fcsv.replace("%r," % RAS[1][1], "1.2.3,", 1)), "line 5: column 'y' is '1.2.3'"),
    (write("duplicate.fcsv", good_fcsv.replace(",PC,", ",AC,")), "line 5: label 'AC' repeats the label of line 4"),
    (write("ijk.fcsv", good_fcsv.replace("= RAS", "= IJK")), "line 2: CoordinateSystem 'IJK' is not supported"),
    (write("syntax.mrk.json", markups(RAS, "RAS").replace('"position"', 'position', 1)), "not valid JSON"),
    (write("short.mrk.json", short_position), "controlPoints[1].position must be three numbers"),
    (write("ijk.mrk.json", markups(RAS, "IJK")), "coordinateSystem is \"IJK\""),
    (write("points.vtk", "not a fiducial file"), "name it .csv, .fcsv or .mrk.json"),
    (os.path.join(work, "absent.fcsv"), "does not exist"),
]
checks.refused(read, cases)

shutil.rmtree(work, ignore_errors=True)
checks.finish()
