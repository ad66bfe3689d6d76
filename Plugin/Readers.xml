<ServerManagerConfiguration>
  <!-- The readers File > Open offers. ParaView 5.11 takes the first reader of a file's extension
       whose CanReadFile says yes, in the order of the proxies' names (vtkSMReaderFactory), and
       preselects it when several can: the "AF" prefix puts the volume and angiogram readers ahead
       of ParaView's own DICOM, PNG and TIFF readers, and each one's CanReadFile declines what it
       should leave to them. The Fiducial Reader keeps its name, behind ParaView's CSV reader, so
       that an ordinary .csv still opens as a table. ParaView's menus leave out every proxy with a
       ReaderFactory hint (pqProxyGroupMenuManager), so Plugin/CMakeLists.txt makes
       ReaderMenus.xml from this file: each reader again without that hint, listed in Sources >
       Stereotaxy, under its name without the prefix (the name of earlier versions' state files),
       or, for a reader without the prefix, under its name with "FromMenu" appended. -->
  <ProxyGroup name="sources">
    <SourceProxy name="AFMedicalVolumeReader"
                 class="vtkAFMedicalVolumeReader"
                 label="Medical Volume Reader">
      <Documentation
        short_help="Reads a CT or MR volume (DICOM series or NIfTI) with its true geometry."
        long_help="Reads a DICOM CT/MR series or a NIfTI-1/2 file into a volume in LPS millimetres, keeping gantry-tilt shear.">
        Reads a NIfTI-1 or NIfTI-2 file (.nii, .nii.gz, .hdr/.img), or a DICOM series: pick any file of
        the series, or a folder and a series. DICOM slices are sorted along their normal; origin,
        spacing and direction come from ImagePositionPatient, ImageOrientationPatient and PixelSpacing
        (LPS mm), and rescale slope and intercept are applied (Hounsfield units for CT). A
        gantry-tilted series keeps its sheared grid: the direction matrix's third column is the step
        between slices, not the slice normal; the tilt angle and the step vector are reported. NIfTI
        geometry comes from the sform, else the qform, else pixdim (x flipped and centred, as
        nibabel), converted from RAS to LPS; scl_slope and scl_inter are applied; a 4D file is a time
        series. The output array is "Intensity" (float). A series with missing or duplicate slices,
        or a folder mixing series, is refused with a message naming the files.
      </Documentation>

      <StringVectorProperty name="FileName" label="File Name" command="SetFileName"
                            number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>
          A NIfTI file, any DICOM file of the series to read, or a folder of DICOM files.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesUIDList" command="GetSeriesUIDList"
                            information_only="1" number_of_elements_per_command="1"
                            repeat_command="1">
        <StringArrayHelper />
        <Documentation>"Automatic", then the DICOM series found in the file's folder.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesDescriptions" label="Series Descriptions"
                            command="GetSeriesDescriptionList" information_only="1"
                            number_of_elements_per_command="1" repeat_command="1">
        <StringArrayHelper />
        <Documentation>Modality, description and size of each series found.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesUID" label="Series UID" command="SetSeriesUID"
                            number_of_elements="1" default_values="Automatic">
        <StringListDomain name="list">
          <RequiredProperties>
            <Property name="SeriesUIDList" function="StringInfo" />
          </RequiredProperties>
        </StringListDomain>
        <Documentation>
          The DICOM series to read. Automatic: the series of the chosen file, or the folder's first series.
        </Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="GantryTiltInfo" label="Gantry Tilt" command="GetGantryTilt"
                            information_only="1" number_of_elements="1" default_values="0">
        <SimpleDoubleInformationHelper />
        <Documentation>
          Angle in degrees between the step from slice to slice and the slice normal, derived from
          positions and orientations (not from the vendor's gantry-tilt tag).
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SliceStepInfo" label="Slice Step" command="GetSliceStep"
                            information_only="1" number_of_elements="3" default_values="0 0 0">
        <SimpleDoubleInformationHelper />
        <Documentation>The vector from one slice's first pixel to the next slice's, LPS mm.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="TimestepValues" information_only="1">
        <TimeStepsInformationHelper />
        <Documentation>The time points of a 4D NIfTI file (seconds).</Documentation>
      </DoubleVectorProperty>

      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <ReaderFactory extensions="nii nii.gz hdr dcm"
                       file_description="Medical Volume (NIfTI, DICOM series)" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="AFAngiogramReader"
                 class="vtkAFAngiogramReader"
                 label="Angiogram Reader">
      <Documentation
        short_help="Reads one frame of an X-ray angiogram (DICOM XA/RF/CR/DX, PNG, TIFF) in pixel coordinates, with its acquisition geometry."
        long_help="Reads an angiogram frame as a 2D image whose point (u, v) is column u, row v of the stored image, with pixel spacing, distances, angles and an optional projection matrix as field data.">
        Reads a DICOM angiogram (XA, RF, CR or DX; single- or multi-frame; uncompressed or any
        compression GDCM decodes), an 8- or 16-bit greyscale PNG, or a greyscale TIFF (8/16-bit or
        float; a multi-page TIFF holds frames). The output is a 2D image in pixel units: origin
        (0, 0, 0), spacing (1, 1, 1), so that point (u, v, 0) is column u, row v of the stored image
        and (0, 0) the centre of the first stored pixel (rows are not flipped). Its point array
        "Intensity" is unsigned short for unsigned 8/16-bit data and float otherwise. Geometry comes
        from the DICOM header (ImagerPixelSpacing, else PixelSpacing; DistanceSourceToDetector;
        DistanceSourceToPatient; PositionerPrimaryAngle and PositionerSecondaryAngle; ViewPosition)
        and from a JSON sidecar (pixel_spacing_mm, source_to_detector_mm, source_to_patient_mm,
        primary_angle_deg, secondary_angle_deg, view_name, modality, image_size_px,
        projection_matrix), whose values replace the header's. Field data: Modality, FrameCount,
        Frame, MetadataSource, and where known PixelSpacing (du, dv mm), PixelSpacingSource,
        ImagerPixelSpacing, SourceToDetectorDistance, SourceToPatientDistance (mm), PrimaryAngle,
        SecondaryAngle (degrees), ViewName, PhotometricInterpretation and ProjectionMatrix (3x4
        row-major, frame mm to pixels). A missing or unsupported file, a frame out of range, a
        malformed sidecar or a non-positive spacing or distance stops the reader with a message.
      </Documentation>

      <StringVectorProperty name="FileName" label="File Name" command="SetFileName"
                            number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>
          The angiogram: a DICOM Part 10 file (XA, RF, CR, DX), a PNG or a TIFF.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SidecarFileName" label="Sidecar File Name"
                            command="SetSidecarFileName" number_of_elements="1" animateable="0"
                            default_values="" panel_visibility="advanced">
        <FileListDomain name="files" />
        <Documentation>
          A JSON sidecar to use. Empty (default): "FILE.json" (angio.png.json) if it exists, else
          FILE with its extension replaced by ".json" (angio.json), else none.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="FrameCount" label="Frame Count" command="GetNumberOfFrames"
                         information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper />
        <Documentation>The number of frames in the file (pages of a TIFF), after reading its header.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="FrameRange" command="GetFrameRange" information_only="1"
                         number_of_elements="2" default_values="0 0">
        <SimpleIntInformationHelper />
        <Documentation>The first and last frame index, 0 and FrameCount - 1.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="Frame" label="Frame" command="SetFrame" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" default_mode="min">
          <RequiredProperties>
            <Property name="FrameRange" function="Range" />
          </RequiredProperties>
        </IntRangeDomain>
        <Documentation>
          The frame to read, 0-based (default 0). A frame outside 0 to FrameCount - 1 is an error.
        </Documentation>
      </IntVectorProperty>

      <Hints>
        <ReaderFactory extensions="dcm png tif tiff"
                       file_description="Angiogram (DICOM XA/RF/CR/DX, PNG, TIFF)" />
        <ShowInMenu category="Stereotaxy" />
        <View type="AngiogramView" />
        <RepresentationType view="AngiogramView" type="Slice" />
        <PipelineIcon name="GEOMETRY" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="FiducialReader"
                 class="vtkAFFiducialReader"
                 label="Fiducial Reader">
      <Documentation
        short_help="Reads labelled 3D points from CSV, 3D Slicer .fcsv or .mrk.json, in LPS millimetres."
        long_help="Reads fiducials or landmarks as vertices with a unique Label array, converting RAS to LPS.">
        Reads labelled points: a CSV file (a header naming label and x, y, z, or l, p, s for LPS,
        or r, a, s for RAS; or no header: x,y,z or label,x,y,z per line), a 3D Slicer markups
        fiducial file (.fcsv, coordinate system from its "# CoordinateSystem" line, RAS when absent)
        or a 3D Slicer markups JSON file (.mrk.json: the first markup's control points, LPS unless
        its coordinateSystem says RAS). The output is one vertex per point with a "Label" string
        point array (unique; a point without a label is "F-n", n its 1-based position), ready for
        Landmark Registration. Field data: CoordinateSystem (of the output), StoredCoordinateSystem
        and FiducialFormat. A malformed file (missing columns, a bad number, a repeated label, an
        unknown coordinate system) stops the reader with the line number and an empty output.
      </Documentation>

      <StringVectorProperty name="FileName" label="File Name" command="SetFileName"
                            number_of_elements="1" animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>A .csv, .fcsv or .mrk.json file of labelled points (mm).</Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="ConvertToLPS" label="Convert To LPS" command="SetConvertToLPS"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          On (default): points stored in RAS are expressed in LPS (x and y negated), the
          coordinates AngioFusion works in. Off: the coordinates stay as stored.
        </Documentation>
      </IntVectorProperty>

      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <ReaderFactory extensions="csv fcsv mrk.json"
                       file_description="Fiducials (CSV, 3D Slicer markups)" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
