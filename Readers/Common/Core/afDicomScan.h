/**
 * @file afDicomScan.h
 * @brief A small, defensive DICOM header scanner for listing a folder's series, and the DICOM
 * string rule both readers share.
 *
 * Listing a folder must survive whatever else lies in it, so the scan does not hand every file to
 * a full DICOM toolkit: it reads a Part 10 file's meta group and data set up to the pixel data
 * (explicit or implicit VR, little or big endian, nested sequences of defined or undefined length),
 * with every length checked against the file, and keeps the few attributes that place an image.
 * Files it cannot read (no "DICM" preamble, deflated, truncated headers) are skipped, not fatal.
 * The Medical Volume Reader lists folders with it; both it and the Angiogram Reader scan a file
 * with it before GDCM sees the file (Debian's GDCM aborts the process on some malformed files).
 */
#pragma once

#include <array>
#include <string>
#include <vector>

namespace af
{
/// A DICOM string value without its padding: trailing spaces and NULs (values are padded to an
/// even length, UIDs with a NUL), and leading spaces. The one trimming rule of AngioFusion's
/// readers, for the header scan and for the values ITK gives (afDicomTag.h). It suits every
/// attribute they read: AE, CS, DS, IS, LO, SH and UI values, whose leading spaces DICOM (PS3.5
/// 6.2) calls insignificant. Do not use it for ST, LT or UT text, whose leading spaces are
/// significant.
std::string TrimDicomText(std::string value);

/// True when the file starts like a DICOM Part 10 file ("DICM" at byte 128).
bool LooksLikeDicom(const std::string& path);

struct DicomScanEntry
{
  std::string File;
  std::string SeriesInstanceUid, Modality, SeriesDescription, SopClassUid;
  int Rows = 0, Columns = 0, Frames = 1, InstanceNumber = 0;
  int BitsAllocated = 0;   ///< (0028,0100), 0 when absent
  int SamplesPerPixel = 1; ///< (0028,0002)
  bool HasPixelData = false;
  bool PixelDataEncapsulated = false;     ///< compressed: undefined length, in fragments
  unsigned long long PixelDataOffset = 0; ///< byte where the pixel data value starts
  unsigned long long PixelDataLength = 0; ///< bytes the pixel data declares (0 when encapsulated)
  unsigned long long FileSize = 0;        ///< bytes
  bool HasPosition = false;
  std::array<double, 3> Position{ 0, 0, 0 };
  std::array<double, 6> Orientation{ 0, 0, 0, 0, 0, 0 };
  std::string PhotometricInterpretation; ///< (0028,0004), "" when absent
  std::string TransferSyntaxUid;         ///< (0002,0010)
  /// PlanarConfiguration (0028,0006), PixelRepresentation (0028,0103), BitsStored (0028,0101) and
  /// HighBit (0028,0102); -1 when absent.
  int PlanarConfiguration = -1, PixelRepresentation = -1, BitsStored = -1, HighBit = -1;
  bool HasFrames = false;                ///< NumberOfFrames (0028,0008) is present
  bool HasFrameIncrementPointer = false; ///< (0028,0009) is present
  /// Refused: no toolkit should be handed the file. Hostile though well-formed so far (sequences
  /// nested more than 16 deep, more than 200,000 elements before the pixel data), a PixelData
  /// longer than the file or than its image, compressed pixel data whose fragments are cut or
  /// malformed, an element after the pixel data cut short, a SamplesPerPixel other than 1, 3 or 4,
  /// a PALETTE COLOR image, an element in a value representation DICOM does not define (or another
  /// than an image attribute's), an undefined length on an element that is not a sequence,
  /// elements out of order, pixel attributes GDCM cannot decode (see CheckImageAttributes in the
  /// source), or cut short (in its meta header, or anywhere before its pixel data): GDCM aborts
  /// the process on such files.
  bool Refused = false;
};

/// Scan one file's header. False (with the reason) when it is not a readable Part 10 file, when
/// its pixel data declares more bytes than the file holds, or when native (uncompressed) pixel
/// data is not the length Rows x Columns x NumberOfFrames x SamplesPerPixel x BitsAllocated / 8
/// says (BitsAllocated 8 over 16-bit data, say); Refused is set for these last two.
bool ScanDicomFile(const std::string& path, DicomScanEntry& entry, std::string& error);

/// Scan a header held in memory: `bytes` are the file's first bytes (the whole file, or at least
/// everything before the pixel data), `fileSize` the whole file's length in bytes, `name` the name
/// used in messages and kept in entry.File. ScanDicomFile reads a file's first 4 MiB and calls it.
bool ScanDicomBytes(std::vector<unsigned char> bytes, unsigned long long fileSize,
                    const std::string& name, DicomScanEntry& entry, std::string& error);

struct DicomSeriesSummary
{
  std::string Uid;
  std::string Description;
  std::vector<std::string> Files; ///< image files of the series (with pixel data)
};

/// Scan a folder (not its subfolders): image files grouped by SeriesInstanceUID, in the order of
/// their first file's name. Non-image objects and unreadable files are left out; `skipped` (when
/// given) gets the scan's message for each file that starts as DICOM ("DICM" at byte 128) but was
/// left out as malformed or refused, so that a reader can say why a series lacks a slice.
std::vector<DicomSeriesSummary> ScanDicomFolder(const std::string& folder,
                                                std::vector<std::string>* skipped = nullptr);
} // namespace af
