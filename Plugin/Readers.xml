<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="MedicalVolumeReader"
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
        <ReaderFactory extensions="nii nii.gz hdr dcm"
                       file_description="Medical Volume (NIfTI, DICOM series)" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
