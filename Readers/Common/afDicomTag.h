/**
 * @file afDicomTag.h
 * @brief DICOM attribute values as ITK's GDCMImageIO gives them, trimmed by the readers' one
 * rule (TrimDicomText, afDicomScan.h).
 *
 * A bridge file: it includes ITK, and is used by the ITK/GDCM side of both readers
 * (Readers/MedicalVolume/afDicomFiles.cxx, Readers/Angiogram/afAngiogramDicom.cxx). Kept free of
 * Eigen on purpose: ITK 5.2 bundles its own Eigen, which must not meet the system Eigen the rest
 * of AngioFusion uses in one translation unit.
 */
#pragma once

#include <itkMetaDataDictionary.h>

#include <string>

namespace af
{
/// The value of attribute `key` ("gggg|eeee", lower-case hex, as GDCMImageIO names them) without
/// its DICOM padding (TrimDicomText); empty when the dictionary does not hold it.
std::string DicomTag(const itk::MetaDataDictionary& dictionary, const char* key);

/// The first number of attribute `key` (a DS or IS value), or `fallback` when the attribute is
/// absent or does not start with a number.
double DicomTagNumber(const itk::MetaDataDictionary& dictionary, const char* key, double fallback);
} // namespace af
