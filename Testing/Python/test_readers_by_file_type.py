"""File > Open gives each file the reader a user expects, with the plugin loaded: ParaView's reader
factory (what File > Open and OpenDataFile ask) picks the Medical Volume Reader for a CT series
file, ahead of ParaView's DICOM readers, and it reads the whole series; the Angiogram Reader for an
XA file and for a greyscale PNG or TIFF with its JSON sidecar; ParaView's own PNG and TIFF readers
for a colour PNG, a colour TIFF and a greyscale PNG without a sidecar; the Fiducial Reader for a
3D Slicer .fcsv and ParaView's CSV reader for a plain .csv table. The files are written by
pydicom and by VTK's own image writers, not by anything of the plugin. The readers are also in
Sources > Stereotaxy: the menu rule of ParaView 5.11 (pqProxyGroupMenuManager: proxies with a
ShowInMenu hint and without a ReaderFactory hint) lists them.
"""
import json
import os
import shutil
import tempfile

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk
from vtkmodules.vtkCommonDataModel import vtkImageData
from vtkmodules.vtkIOImage import vtkPNGWriter, vtkTIFFWriter

from af_dicom_writer import write_projection, write_series
from af_test_support import Checks, load_plugin, parse_args

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
work = tempfile.mkdtemp(prefix="af_readers_")
with open(os.path.join(work, "points.fcsv"), "w") as f:
    f.write("# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n"
            "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n"
            "1,1.0,2.0,3.0,0,0,0,1,1,1,0,F-1,,\n")
with open(os.path.join(work, "table.csv"), "w") as f:
    f.write("time,pressure,flow\n0,1.5,2.5\n1,1.6,2.4\n")
session = servermanager.ActiveConnection.Session
factory = servermanager.vtkSMProxyManager.GetProxyManager().GetReaderFactory()
factory.UpdateAvailableReaders()


def vtk_image(pixels):
    """A vtkImageData of (rows, columns[, components]) uint8 pixels for VTK's writers."""
    pixels = np.ascontiguousarray(pixels)
    rows, columns = pixels.shape[:2]
    image = vtkImageData()
    image.SetDimensions(columns, rows, 1)
    components = 1 if pixels.ndim == 2 else pixels.shape[2]
    array = numpy_to_vtk(pixels.reshape(rows * columns, components), deep=True)
    image.GetPointData().SetScalars(array)
    return image


def write_with(writer, path, pixels):
    writer.SetFileName(path)
    writer.SetInputData(vtk_image(pixels))
    writer.Write()
    return path


def sidecar(path):
    with open(path + ".json", "w") as f:
        json.dump({"pixel_spacing_mm": [0.3, 0.3]}, f)
    return path


PARAVIEW = "ParaView's own"
fcsv = os.path.join(work, "points.fcsv")
table_csv = os.path.join(work, "table.csv")
rng = np.random.default_rng(5)
grey = rng.integers(0, 255, size=(40, 60)).astype(np.uint8)
colour = rng.integers(0, 255, size=(40, 60, 3)).astype(np.uint8)

# A CT series of 7 slices, 2.5 mm apart; an XA angiogram.
ct_folder = os.path.join(work, "ct")
volume = rng.normal(40.0, 20.0, size=(7, 32, 24))
ct_files = write_series(ct_folder, volume, [1, 0, 0], [0, 1, 0], [[0.0, 0.0, 2.5 * k] for k in range(7)], (0.8, 0.7))
xa = write_projection(os.path.join(work, "angio.dcm"), grey.astype(np.uint16) * 10, "XA",
                      imager_pixel_spacing=(0.3, 0.3))

files = {
    "a CT series file": (ct_files[3], "AFMedicalVolumeReader"),
    "an XA angiogram": (xa, "AFAngiogramReader"),
    "a greyscale PNG with a sidecar": (sidecar(write_with(vtkPNGWriter(), os.path.join(work, "angio.png"), grey)),
                                       "AFAngiogramReader"),
    "a greyscale TIFF with a sidecar": (sidecar(write_with(vtkTIFFWriter(), os.path.join(work, "angio.tif"), grey)),
                                        "AFAngiogramReader"),
    "a colour PNG": (write_with(vtkPNGWriter(), os.path.join(work, "photo.png"), colour), PARAVIEW),
    "a colour PNG with a JSON beside it": (sidecar(write_with(vtkPNGWriter(), os.path.join(work, "chart.png"), colour)),
                                           PARAVIEW),
    "a greyscale PNG without a sidecar": (write_with(vtkPNGWriter(), os.path.join(work, "scan.png"), grey), PARAVIEW),
    "an ordinary (colour) TIFF": (write_with(vtkTIFFWriter(), os.path.join(work, "photo.tif"), colour), PARAVIEW),
    "a 3D Slicer .fcsv": (fcsv, "FiducialReader"),
}


def offered(path):
    readers = factory.GetReaders(path, session)
    return [readers.GetString(i) for i in range(1, readers.GetLength(), 3)]


for what, (path, expected) in files.items():
    found = factory.CanReadFile(path, session)
    name = factory.GetReaderName() if found else None
    if expected == PARAVIEW:
        # What ParaView alone would pick: the first of its own readers that can read the file.
        expected = next((n for n in offered(path) if not n.startswith("AF")), None)
        checks.expect(expected is not None and not any(n.startswith("AF") for n in offered(path)),
                      "%s: no reader of the plugin claims it (%s)" % (what, offered(path)))
    print("%-36s -> %s" % (what, name))
    checks.expect(name == expected and name is not None, "%s: File > Open picks %s (got %s)" % (what, expected, name))

found = factory.CanReadFile(table_csv, session)
name = factory.GetReaderName() if found else None
print("%-36s -> %s" % ("a plain .csv table", name))
checks.expect(name == "CSVReader", "a plain .csv table: File > Open picks ParaView's CSV reader (got %s)" % name)

# Where several readers can read a file, the GUI asks and preselects the first it lists.
readers = factory.GetReaders(ct_files[3], session)
names = [readers.GetString(i) for i in range(1, readers.GetLength(), 3)]
print("readers offered for the CT file, in the order the GUI lists them:", names)
checks.expect(names[:1] == ["AFMedicalVolumeReader"] and "DICOMReaderSingle" in names,
              "the CT file: the Medical Volume Reader comes first, ahead of %s" % names[1:])

# What OpenDataFile makes of the CT file: the whole series, its true spacing.
opened = OpenDataFile(ct_files[3])
opened.UpdatePipeline()
extent = opened.GetDataInformation().GetExtent()
checks.expect(opened.GetXMLLabel() == "Medical Volume Reader" and extent[5] - extent[4] + 1 == 7,
              "OpenDataFile reads all 7 slices with the Medical Volume Reader (extent %s)" % (extent,))
spacing = servermanager.Fetch(opened).GetSpacing()
checks.expect(np.allclose(spacing, (0.7, 0.8, 2.5)), "the series' spacing 0.7 x 0.8 x 2.5 mm (got %s)" % (spacing,))
Delete(opened)

# The greyscale PNG opens as an angiogram; the colour one as ParaView's image (3 components).
angiogram = OpenDataFile(files["a greyscale PNG with a sidecar"][0])
angiogram.UpdatePipeline()
checks.expect(angiogram.GetXMLLabel() == "Angiogram Reader", "the greyscale PNG with a sidecar opens as an angiogram")
Delete(angiogram)
photo = OpenDataFile(files["a colour PNG"][0])
photo.UpdatePipeline()
information = photo.GetDataInformation()
checks.expect(photo.GetXMLLabel() != "Angiogram Reader" and 40 * 60 in (information.GetNumberOfPoints(),
                                                                          information.GetNumberOfCells()),
              "the colour PNG opens with ParaView's %s, all its pixels (as points or cells)" % photo.GetXMLLabel())
Delete(photo)

# Sources > Stereotaxy, by ParaView 5.11's menu rule.
definitions = servermanager.ProxyManager().GetProxyDefinitionManager()
iterator = definitions.NewSingleGroupIterator("sources")
iterator.GoToFirstItem()
menu = []
while not iterator.IsDoneWithTraversal():
    prototype = servermanager.ProxyManager().GetPrototypeProxy("sources", iterator.GetProxyName())
    hints = prototype.GetHints() if prototype else None
    if hints is not None and hints.FindNestedElementByName("ReaderFactory") is None:
        shown = hints.FindNestedElementByName("ShowInMenu")
        if shown is not None and shown.GetAttribute("category") == "Stereotaxy":
            menu.append(prototype.GetXMLLabel())
    iterator.GoToNextItem()
print("Sources > Stereotaxy:", sorted(menu))
checks.expect({"Medical Volume Reader", "Angiogram Reader", "Fiducial Reader", "Stereotactic Phantom"} <= set(menu),
              "Sources > Stereotaxy lists the three readers and the phantom (%s)" % sorted(menu))
# The menu's Medical Volume Reader (the twin the menu makes) reads the series as File > Open's does.
twin = servermanager.ProxyManager().NewProxy("sources", "MedicalVolumeReader")
twin.GetProperty("FileName").SetElement(0, ct_files[0])
twin.UpdateVTKObjects()
twin.UpdatePipeline()
extent = twin.GetDataInformation().GetExtent()
checks.expect(extent[5] - extent[4] + 1 == 7, "Sources > Stereotaxy > Medical Volume Reader reads the series")

shutil.rmtree(work, ignore_errors=True)
checks.finish()
