"""Write synthetic DICOM CT series with pydicom, independently of the reader under test."""
import datetime
import os

import numpy as np
import pydicom
from pydicom.dataset import FileDataset, FileMetaDataset
from pydicom.uid import ExplicitVRLittleEndian, generate_uid

CT_IMAGE_STORAGE = "1.2.840.10008.5.1.4.1.1.2"
MR_IMAGE_STORAGE = "1.2.840.10008.5.1.4.1.1.4"


def write_series(folder, volume_hu, row_direction, column_direction, positions, pixel_spacing,
                 slice_thickness=1.0, series_uid=None, description="synthetic", rescale=(1.0, -1024.0),
                 prefix="slice", modality="CT", study_uid=None):
    """Write one CT (or MR) slice file per entry of `positions` (LPS mm of each slice's first pixel).

    volume_hu: array (slices, rows, columns) in HU; stored as uint16 with the given rescale
    (slope, intercept). pixel_spacing: (row spacing, column spacing) as DICOM orders them.
    """
    os.makedirs(folder, exist_ok=True)
    series_uid = series_uid or generate_uid()
    study_uid = study_uid or generate_uid()
    sop_class = MR_IMAGE_STORAGE if modality == "MR" else CT_IMAGE_STORAGE
    frame_uid = generate_uid()
    slope, intercept = rescale
    stored = np.clip(np.round((volume_hu - intercept) / slope), 0, 65535).astype(np.uint16)
    paths = []
    for k, position in enumerate(positions):
        meta = FileMetaDataset()
        meta.MediaStorageSOPClassUID = sop_class
        meta.MediaStorageSOPInstanceUID = generate_uid()
        meta.TransferSyntaxUID = ExplicitVRLittleEndian
        path = os.path.join(folder, "%s_%03d.dcm" % (prefix, k))
        ds = FileDataset(path, {}, file_meta=meta, preamble=b"\0" * 128)
        ds.SOPClassUID = sop_class
        ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
        ds.StudyInstanceUID = study_uid
        ds.SeriesInstanceUID = series_uid
        ds.FrameOfReferenceUID = frame_uid
        ds.Modality = modality
        ds.SeriesDescription = description
        ds.PatientName = "Phantom^AngioFusion"
        ds.PatientID = "AF0001"
        ds.StudyDate = datetime.date.today().strftime("%Y%m%d")
        ds.InstanceNumber = k + 1
        ds.ImagePositionPatient = [float(x) for x in position]
        ds.ImageOrientationPatient = [float(x) for x in list(row_direction) + list(column_direction)]
        ds.PixelSpacing = [float(pixel_spacing[0]), float(pixel_spacing[1])]
        ds.SliceThickness = float(slice_thickness)
        ds.Rows, ds.Columns = stored.shape[1], stored.shape[2]
        ds.SamplesPerPixel = 1
        ds.PhotometricInterpretation = "MONOCHROME2"
        ds.BitsAllocated = 16
        ds.BitsStored = 16
        ds.HighBit = 15
        ds.PixelRepresentation = 0
        ds.RescaleSlope = float(slope)
        ds.RescaleIntercept = float(intercept)
        ds.PixelData = stored[k].tobytes()
        ds.is_little_endian = True
        ds.is_implicit_VR = False
        ds.save_as(path, write_like_original=False)
        paths.append(path)
    return paths


SOP_CLASSES = {
    "XA": "1.2.840.10008.5.1.4.1.1.12.1",   # X-Ray Angiographic Image Storage
    "RF": "1.2.840.10008.5.1.4.1.1.12.2",   # X-Ray Radiofluoroscopic Image Storage
    "CR": "1.2.840.10008.5.1.4.1.1.1",      # Computed Radiography Image Storage
    "DX": "1.2.840.10008.5.1.4.1.1.1.1",    # Digital X-Ray Image Storage - For Presentation
}


def write_projection(path, frames, modality="XA", imager_pixel_spacing=None, pixel_spacing=None,
                     source_to_detector=None, source_to_patient=None, primary_angle=None,
                     secondary_angle=None, view_position=None, compress=False, extra=None):
    """Write one projection radiograph (XA, RF, CR, DX) with pydicom.

    frames: array (frames, rows, columns) or (rows, columns) of uint8 or uint16, stored as is
    (row 0 of each frame first). Spacings are (row spacing, column spacing) as DICOM orders them;
    a tag given as None is left out. compress: RLE Lossless instead of explicit VR little endian.
    extra: {keyword: value} set last (for malformed values).
    """
    frames = np.asarray(frames)
    if frames.ndim == 2:
        frames = frames[np.newaxis]
    meta = FileMetaDataset()
    meta.MediaStorageSOPClassUID = SOP_CLASSES[modality]
    meta.MediaStorageSOPInstanceUID = generate_uid()
    meta.TransferSyntaxUID = ExplicitVRLittleEndian
    ds = FileDataset(path, {}, file_meta=meta, preamble=b"\0" * 128)
    ds.SOPClassUID = meta.MediaStorageSOPClassUID
    ds.SOPInstanceUID = meta.MediaStorageSOPInstanceUID
    ds.StudyInstanceUID = generate_uid()
    ds.SeriesInstanceUID = generate_uid()
    ds.Modality = modality
    ds.PatientName = "Phantom^AngioFusion"
    ds.PatientID = "AF0001"
    ds.StudyDate = datetime.date.today().strftime("%Y%m%d")
    ds.InstanceNumber = 1
    ds.Rows, ds.Columns = frames.shape[1], frames.shape[2]
    if len(frames) > 1 or modality in ("XA", "RF"):
        ds.NumberOfFrames = len(frames)
        ds.FrameTime = 66.7
        ds.FrameIncrementPointer = pydicom.tag.Tag("FrameTime")
    ds.SamplesPerPixel = 1
    ds.PhotometricInterpretation = "MONOCHROME2"
    bits = 8 * frames.dtype.itemsize
    ds.BitsAllocated = bits
    ds.BitsStored = bits
    ds.HighBit = bits - 1
    ds.PixelRepresentation = 0
    for keyword, value in (("ImagerPixelSpacing", imager_pixel_spacing), ("PixelSpacing", pixel_spacing)):
        if value is not None:
            setattr(ds, keyword, [float(x) for x in value])
    for keyword, value in (("DistanceSourceToDetector", source_to_detector),
                           ("DistanceSourceToPatient", source_to_patient),
                           ("PositionerPrimaryAngle", primary_angle),
                           ("PositionerSecondaryAngle", secondary_angle)):
        if value is not None:
            setattr(ds, keyword, float(value))
    if view_position is not None:
        ds.ViewPosition = view_position
    for keyword, value in (extra or {}).items():
        setattr(ds, keyword, value)
    ds.is_little_endian = True
    ds.is_implicit_VR = False
    if compress:
        from pydicom.uid import RLELossless
        ds.compress(RLELossless, frames if len(frames) > 1 else frames[0])
    else:
        ds.PixelData = np.ascontiguousarray(frames).tobytes()
    ds.save_as(path, write_like_original=False)
    return path
