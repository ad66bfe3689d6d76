"""Real data loads with plausible ranges and geometry: the InVesalius head CT (written here as a
DICOM series with pydicom, and as NIfTI with nibabel) and the Colin27 MRI (NIfTI). Both come
from Debian packages through scripts/fetch-sample-data.sh."""
import os
import plistlib
import shutil
import tarfile
import tempfile

import nibabel
import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy

from af_test_support import Checks, captured_messages, load_plugin, parse_args
from af_dicom_writer import write_series

from paraview import servermanager
from paraview.simple import *

args = parse_args()
load_plugin(args.plugin, globals())
checks = Checks()
root = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
cranium = os.path.join(root, "data/invesalius/usr/share/doc/invesalius-examples/examples/Cranium.inv3")
colin = os.path.join(root, "data/mricron/usr/share/mricron/templates/ch2.nii.gz")
for path in (cranium, colin):
    if not os.path.exists(path):
        print("FAILED: %s is missing; run scripts/fetch-sample-data.sh" % path)
        print("0 passed, 1 failed")
        raise SystemExit(1)
work = tempfile.mkdtemp(prefix="af_real_")


def read(path):
    made = []
    messages = captured_messages(lambda: (made.append(MedicalVolumeReader(FileName=path)), made[0].UpdatePipeline()))
    image = servermanager.Fetch(made[0])
    w, h, s = image.GetDimensions()
    voxels = vtk_to_numpy(image.GetPointData().GetArray("Intensity")).reshape(s, h, w) if s else None
    return made[0], image, voxels, messages


# The head CT: an InVesalius project holds int16 HU as (z, y, x) and its spacing (x, y, z).
with tarfile.open(cranium) as tar:
    tar.extractall(work)
folder = os.path.join(work, [d for d in os.listdir(work) if os.path.isdir(os.path.join(work, d))][0])
with open(os.path.join(folder, "main.plist"), "rb") as f:
    project = plistlib.load(f)
shape = project["matrix"]["shape"]
spacing = [float(s) for s in project["spacing"]]
hu = np.fromfile(os.path.join(folder, project["matrix"]["filename"]), dtype="<i2").reshape(shape)
checks.expect(list(hu.shape) == [108, 256, 256], "the head CT is 108 x 256 x 256 (z, y, x)")

series = os.path.join(work, "head_ct")
start = np.array([-0.5 * spacing[0] * 255, -0.5 * spacing[1] * 255, -80.0])
positions = [start + np.array([0.0, 0.0, spacing[2] * k]) for k in range(shape[0])]
write_series(series, hu.astype(np.float64), [1, 0, 0], [0, 1, 0], positions, (spacing[1], spacing[0]),
             slice_thickness=spacing[2], description="InVesalius Cranium", rescale=(1.0, -1024.0))
reader, image, voxels, messages = read(os.path.join(series, "slice_050.dcm"))
checks.expect(image.GetDimensions() == (256, 256, 108), "the DICOM head CT's dimensions: %s" % (image.GetDimensions(),))
checks.expect(np.allclose(image.GetSpacing(), [spacing[0], spacing[1], spacing[2]], atol=1e-5),
              "its spacing %s" % (image.GetSpacing(),))
checks.expect(np.allclose(image.GetOrigin(), start, atol=1e-4), "its origin is the first slice's position")
checks.expect(voxels is not None and np.array_equal(voxels, np.maximum(hu, -1024).astype(np.float32)),
              "its voxels are the CT's Hounsfield units")
checks.expect(voxels.min() <= -1000 and 1500 <= voxels.max() <= 4000, "HU range %g..%g is a head CT's" % (voxels.min(), voxels.max()))
air = np.mean(voxels[:, :10, :10])
checks.expect(air < -900, "the corners are air (%g HU)" % air)
Delete(reader)

# The same CT as NIfTI (nibabel writes RAS: flip x and y to keep LPS).
affine = np.diag([-spacing[0], -spacing[1], spacing[2], 1.0])
affine[:3, 3] = [-start[0], -start[1], start[2]]
nifti = os.path.join(work, "head_ct.nii.gz")
nibabel.save(nibabel.Nifti1Image(hu.transpose(2, 1, 0).astype(np.int16), affine), nifti)
reader, image, nifti_voxels, messages = read(nifti)
checks.expect(np.allclose(image.GetOrigin(), start, atol=1e-3), "the NIfTI head CT lands where the DICOM one does")
checks.expect(nifti_voxels is not None and np.array_equal(nifti_voxels, hu.astype(np.float32)), "NIfTI voxels match")
Delete(reader)

# Colin27: 1 mm T1 MRI in MNI space.
reader, image, voxels, messages = read(colin)
reference = nibabel.load(colin)
checks.expect(image.GetDimensions() == tuple(reference.shape[:3]), "Colin27's dimensions %s" % (image.GetDimensions(),))
checks.expect(np.allclose(image.GetSpacing(), [1, 1, 1], atol=1e-4), "Colin27 has 1 mm voxels")
lps = np.diag([-1.0, -1.0, 1.0]) @ reference.affine[:3]
checks.expect(np.allclose(image.GetOrigin(), lps[:, 3], atol=1e-3), "Colin27's origin follows its affine")
corners = np.array([np.array(image.GetOrigin()), np.array(image.GetOrigin()) + lps[:, :3] @ (np.array(reference.shape[:3]) - 1)])
checks.expect(np.all(np.abs(corners) < 130), "Colin27 spans a head in MNI mm: %s" % corners.tolist())
checks.expect(voxels.min() >= 0 and voxels.max() > 50, "Colin27 intensities %g..%g" % (voxels.min(), voxels.max()))
checks.expect(np.mean(voxels[voxels.shape[0] // 2, voxels.shape[1] // 2 - 10:voxels.shape[1] // 2 + 10,
                              voxels.shape[2] // 2 - 10:voxels.shape[2] // 2 + 10]) > np.mean(voxels[:5, :5, :5]),
              "the brain is brighter than the corner air")
Delete(reader)

shutil.rmtree(work, ignore_errors=True)
checks.finish()
