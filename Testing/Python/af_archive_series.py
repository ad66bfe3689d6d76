"""The series the DICOM Archive tests put on their Orthanc, written with pydicom: a gantry-tilted
CT and an XA angiogram of one patient's study, an MR of another patient's study, and a CT with a
missing slice that the Medical Volume Reader must refuse, and a 512 x 512 CT and an RLE-compressed
XA of a third patient."""
import math
import os

import numpy as np
import pydicom
from pydicom.uid import generate_uid

from af_dicom_writer import write_projection, write_series


def retag(paths, **tags):
    """Set the same attributes (PatientName, StudyDate...) in every file of paths."""
    for path in paths:
        ds = pydicom.dcmread(path)
        for keyword, value in tags.items():
            setattr(ds, keyword, value)
        ds.save_as(path, write_like_original=False)


def write_test_studies(folder, ct_slices=24, big_slices=64, seed=7):
    rng = np.random.default_rng(seed)
    series = {}
    doe = dict(PatientName="DOE^JOHN", PatientID="AF-DOE-1", StudyDate="20240105",
               AccessionNumber="ACC100", StudyDescription="Stereotactic planning")
    roe = dict(PatientName="ROE^JANE", PatientID="AF-ROE-2", StudyDate="20230610",
               AccessionNumber="ACC200", StudyDescription="Follow-up MR")
    doe_study, roe_study = generate_uid(), generate_uid()

    # A CT tilted by 15 degrees: its slices step along the table, not along their normal.
    t = math.radians(15.0)
    volume = rng.integers(-1000, 2000, size=(ct_slices, 40, 48)).astype(np.float64)
    row, column = np.array([1.0, 0.0, 0.0]), np.array([0.0, math.cos(t), math.sin(t)])
    start = np.array([-30.0, -20.0, 400.0])
    positions = [start + np.array([0.0, 0.0, 2.0 * k]) for k in range(ct_slices)]
    paths = write_series(os.path.join(folder, "ct"), volume, row, column, positions, (0.7, 0.6),
                         description="head CT tilted 15", study_uid=doe_study)
    retag(paths, SeriesNumber=2, **doe)
    series["CT"] = dict(paths=paths, folder=os.path.join(folder, "ct"), study=doe_study,
                        uid=str(pydicom.dcmread(paths[0]).SeriesInstanceUID), **doe)

    # An oblique MR of another patient.
    a = math.radians(20.0)
    mr = rng.integers(0, 1200, size=(10, 36, 30)).astype(np.float64)
    row = np.array([math.cos(a), math.sin(a), 0.0])
    column = np.array([-math.sin(a), math.cos(a), 0.0])
    normal = np.cross(row, column)
    positions = [np.array([10.0, -5.0, 20.0]) + 3.0 * k * normal for k in range(mr.shape[0])]
    paths = write_series(os.path.join(folder, "mr"), mr, row, column, positions, (1.1, 0.9),
                         description="T1 oblique", modality="MR", study_uid=roe_study, rescale=(1.0, 0.0))
    retag(paths, SeriesNumber=5, **roe)
    series["MR"] = dict(paths=paths, folder=os.path.join(folder, "mr"), study=roe_study,
                        uid=str(pydicom.dcmread(paths[0]).SeriesInstanceUID), **roe)

    # A two-frame XA angiogram in the CT's study.
    os.makedirs(os.path.join(folder, "xa"), exist_ok=True)
    frames = rng.integers(0, 4000, size=(2, 64, 80)).astype(np.uint16)
    xa = write_projection(os.path.join(folder, "xa", "angio.dcm"), frames, modality="XA",
                          imager_pixel_spacing=(0.3, 0.3), source_to_detector=1100.0,
                          source_to_patient=750.0, primary_angle=-90.0, secondary_angle=0.0)
    retag([xa], StudyInstanceUID=doe_study, SeriesNumber=7, SeriesDescription="DSA lateral", **doe)
    series["XA"] = dict(paths=[xa], folder=os.path.join(folder, "xa"), study=doe_study,
                        uid=str(pydicom.dcmread(xa).SeriesInstanceUID), **doe)

    # A CT with slice 3 missing: the archive has it all, the reader refuses it.
    volume = rng.integers(-1000, 1000, size=(8, 16, 16)).astype(np.float64)
    positions = [np.array([0.0, 0.0, 2.0 * k]) for k in range(8)]
    paths = write_series(os.path.join(folder, "gap"), volume, [1, 0, 0], [0, 1, 0], positions, (1.0, 1.0),
                         description="CT with a gap", study_uid=roe_study)
    os.remove(paths[3])
    paths = paths[:3] + paths[4:]
    retag(paths, SeriesNumber=9, **roe)
    series["GAP"] = dict(paths=paths, folder=os.path.join(folder, "gap"), study=roe_study,
                         uid=str(pydicom.dcmread(paths[0]).SeriesInstanceUID), **roe)

    # A 512 x 512 x big_slices CT (32 MB for 64 slices) of a third patient: the retrieval timed,
    # and the one the server is stopped in the middle of (larger than the sockets' buffers).
    big = dict(PatientName="BIG^VOLUME", PatientID="AF-BIG-3", StudyDate="20220315",
               AccessionNumber="ACC300", StudyDescription="Timing")
    volume = rng.integers(-1000, 2000, size=(big_slices, 512, 512)).astype(np.float64)
    positions = [np.array([-128.0, -128.0, 0.0]) + np.array([0.0, 0.0, 1.0 * k]) for k in range(big_slices)]
    paths = write_series(os.path.join(folder, "big"), volume, [1, 0, 0], [0, 1, 0], positions, (0.5, 0.5),
                         description="512 CT")
    retag(paths, SeriesNumber=3, **big)
    series["BIG"] = dict(paths=paths, folder=os.path.join(folder, "big"),
                         study=str(pydicom.dcmread(paths[0]).StudyInstanceUID),
                         uid=str(pydicom.dcmread(paths[0]).SeriesInstanceUID), **big)

    # An RLE-compressed angiogram in the third patient's study: the server may send it as stored
    # (WADO-RS) or transcode it for the transfer syntax C-GET negotiated.
    os.makedirs(os.path.join(folder, "rle"), exist_ok=True)
    frames = rng.integers(0, 4000, size=(1, 48, 56)).astype(np.uint16)
    rle = write_projection(os.path.join(folder, "rle", "angio_rle.dcm"), frames, modality="XA",
                           imager_pixel_spacing=(0.2, 0.2), source_to_detector=1000.0, compress=True)
    retag([rle], StudyInstanceUID=series["BIG"]["study"], SeriesNumber=8, SeriesDescription="DSA RLE", **big)
    series["RLE"] = dict(paths=[rle], folder=os.path.join(folder, "rle"), study=series["BIG"]["study"],
                         uid=str(pydicom.dcmread(rle).SeriesInstanceUID), **big)
    return series
