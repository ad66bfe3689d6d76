<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="StereotacticPhantom"
                 class="vtkAFStereotacticPhantom"
                 label="Stereotactic Phantom">
      <Documentation
        short_help="Analytic head phantom in a stereotactic frame, with simulated CT/MR and stereo angiograms."
        long_help="Creates the AngioFusion stereotactic phantom analytically, independent of every filter it tests.">
        A head of nested ellipsoids (scalp, skull, brain, two ventricles, a lesion) with a vessel tree,
        fixed in a stereotactic frame with N-localizer rods (three plates for CT, five for MR) and four
        DSA plates of steel pellets (frame model "AngioFusionPhantom"). Output 0 "Volume" is the CT or
        MR series in scanner (DICOM LPS) millimetres with its true origin, spacing and direction; arrays
        "Intensity" (HU for CT, T1-weighted a.u. for MR) and "TissueLabel". Outputs 1 to 4 are the
        simulated angiograms, a stereo pair for the PA and the lateral direction (PA_Left, PA_Right,
        LAT_Left, LAT_Right), each the exact line integral of attenuation along every ray:
        "Unsubtracted" (anatomy, contrast-filled vessels and pellets), "Subtracted" (contrast only)
        and "Markers" (pellets only); pixel (u, v) = (column, row), (0, 0) the centre of the first
        pixel. Output 5 "Truth" lists every pellet and rod in frame and scanner millimetres with each
        pellet's projection in every view. Every output carries the truth as field data: the frame's
        pose (FrameFromScanner), the 3x4 projection matrices (row-major, frame mm to pixels), pellet
        and rod positions.
      </Documentation>

      <OutputPort name="Volume" index="0" />
      <OutputPort name="PA_Left" index="1" />
      <OutputPort name="PA_Right" index="2" />
      <OutputPort name="LAT_Left" index="3" />
      <OutputPort name="LAT_Right" index="4" />
      <OutputPort name="Truth" index="5" />

      <IntVectorProperty name="Modality" label="Modality" command="SetModality"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="CT" />
          <Entry value="1" text="MR" />
        </EnumerationDomain>
        <Documentation>
          CT gives Hounsfield units and the three CT localizer plates (right, left, anterior); MR gives
          T1-weighted intensities and five plates (posterior and superior added).
        </Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SliceOrientation" label="Slice Orientation"
                         command="SetSliceOrientation" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Axial" />
          <Entry value="1" text="Coronal" />
          <Entry value="2" text="Sagittal" />
        </EnumerationDomain>
        <Documentation>The orientation of the slices in the scanner.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="SliceDimensions" label="Slice Dimensions"
                         command="SetSliceDimensions" number_of_elements="2"
                         default_values="256 256">
        <IntRangeDomain name="range" min="1 1" max="4096 4096" />
        <Documentation>Pixels per slice: columns, rows.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="PixelSpacing" label="Pixel Spacing" command="SetPixelSpacing"
                            number_of_elements="2" default_values="1.0 1.0">
        <Documentation>In-plane pixel spacing in mm along columns and rows (must be positive).</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="NumberOfSlices" label="Number Of Slices" command="SetNumberOfSlices"
                         number_of_elements="1" default_values="64">
        <IntRangeDomain name="range" min="1" max="4096" />
        <Documentation>How many slices the series holds.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="SliceSpacing" label="Slice Spacing" command="SetSliceSpacing"
                            number_of_elements="1" default_values="2.0">
        <Documentation>Distance between slice centres along the table, mm (must be positive).</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SliceThickness" label="Slice Thickness"
                            command="SetSliceThickness" number_of_elements="1" default_values="2.0">
        <Documentation>
          Slice thickness in mm along the slice normal: each voxel averages the phantom over its pixel
          and this thickness (a rectangular slice profile).
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="GantryTilt" label="Gantry Tilt" command="SetGantryTilt"
                            number_of_elements="1" default_values="0.0">
        <DoubleRangeDomain name="range" min="-45" max="45" />
        <Documentation>
          Gantry tilt in degrees (-45 to 45, axial slices only): each slice plane turns about its
          column axis while the slices still step along the table, so the grid is sheared; the
          direction matrix's third column is the table axis.
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="FrameRotation" label="Frame Rotation" command="SetFrameRotation"
                            number_of_elements="3" default_values="2.0 -1.5 3.0">
        <Documentation>
          The frame's orientation in the scanner, degrees about the scanner's x, then y, then z axis
          (the rotation of scannerFromFrame).
        </Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="FrameTranslation" label="Frame Translation"
                            command="SetFrameTranslation" number_of_elements="3"
                            default_values="1.5 -4.0 6.0">
        <Documentation>The frame origin's position in the scanner, mm.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="PartialVolumeSamples" label="Partial Volume Samples"
                         command="SetPartialVolumeSamples" number_of_elements="1" default_values="2">
        <IntRangeDomain name="range" min="1" max="8" />
        <Documentation>
          Samples per pixel axis that average a voxel crossed by a surface (1 samples voxel centres only).
        </Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="NoiseStandardDeviation" label="Noise Standard Deviation"
                            command="SetNoiseStandardDeviation" number_of_elements="1"
                            default_values="0.0">
        <Documentation>Gaussian noise added to the volume, in image units (HU or a.u.).</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="Seed" label="Seed" command="SetSeed" number_of_elements="1"
                         default_values="1">
        <Documentation>Seed of the noise; the same seed gives the same noise on any number of threads.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="GenerateAngiograms" label="Generate Angiograms"
                         command="SetGenerateAngiograms" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Compute the four angiograms (outputs 1 to 4); off when only the volume is needed.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="AngiogramDimensions" label="Angiogram Dimensions"
                         command="SetAngiogramDimensions" number_of_elements="2"
                         default_values="512 512">
        <IntRangeDomain name="range" min="1 1" max="4096 4096" />
        <Documentation>Angiogram size in pixels: width (u), height (v).</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="DetectorPixelSpacing" label="Detector Pixel Spacing"
                            command="SetDetectorPixelSpacing" number_of_elements="1"
                            default_values="0.4">
        <Documentation>Imager pixel spacing at the detector, mm.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SourceToDetectorDistance" label="Source To Detector Distance"
                            command="SetSourceToDetectorDistance" number_of_elements="1"
                            default_values="1000.0">
        <Documentation>Distance from the X-ray source to the detector, mm.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="SourceToIsocenterDistance" label="Source To Isocenter Distance"
                            command="SetSourceToIsocenterDistance" number_of_elements="1"
                            default_values="750.0">
        <Documentation>Distance from the X-ray source to the isocentre (source to patient), mm.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="Isocenter" label="Isocenter" command="SetIsocenter"
                            number_of_elements="3" default_values="0.0 0.0 0.0">
        <Documentation>The C-arm's centre of rotation in frame mm.</Documentation>
      </DoubleVectorProperty>

      <DoubleVectorProperty name="StereoAngle" label="Stereo Angle" command="SetStereoAngle"
                            number_of_elements="1" default_values="7.0">
        <DoubleRangeDomain name="range" min="0" max="30" />
        <Documentation>
          Angle in degrees between the two views of a stereo pair, a rotation of the C-arm about the
          frame's vertical axis (the thesis used about 7 degrees of gantry angulation).
        </Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="DetectorSubsamples" label="Detector Subsamples"
                         command="SetDetectorSubsamples" number_of_elements="1" default_values="3">
        <IntRangeDomain name="range" min="1" max="8" />
        <Documentation>Rays per pixel axis averaged over each detector pixel's area.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="AngiogramNoise" label="Angiogram Noise"
                            command="SetAngiogramNoise" number_of_elements="1" default_values="0.0">
        <Documentation>Gaussian noise added to the angiograms' line integrals (dimensionless).</Documentation>
      </DoubleVectorProperty>

      <PropertyGroup label="Tomography">
        <Property name="Modality" />
        <Property name="SliceOrientation" />
        <Property name="SliceDimensions" />
        <Property name="PixelSpacing" />
        <Property name="NumberOfSlices" />
        <Property name="SliceSpacing" />
        <Property name="SliceThickness" />
        <Property name="GantryTilt" />
        <Property name="PartialVolumeSamples" />
        <Property name="NoiseStandardDeviation" />
        <Property name="Seed" />
      </PropertyGroup>
      <PropertyGroup label="Frame Pose In Scanner">
        <Property name="FrameRotation" />
        <Property name="FrameTranslation" />
      </PropertyGroup>
      <PropertyGroup label="Angiography">
        <Property name="GenerateAngiograms" />
        <Property name="AngiogramDimensions" />
        <Property name="DetectorPixelSpacing" />
        <Property name="SourceToDetectorDistance" />
        <Property name="SourceToIsocenterDistance" />
        <Property name="Isocenter" />
        <Property name="StereoAngle" />
        <Property name="DetectorSubsamples" />
        <Property name="AngiogramNoise" />
      </PropertyGroup>

      <Hints>
        <ShowInMenu category="Stereotaxy" />
        <!-- After Apply: the volume as a volume in the 3D view, each angiogram as an image in a
             view of its own, the truth table only when asked for. -->
        <RepresentationType view="RenderView" type="Volume" port="0" />
        <View type="AngiogramView" port="1" />
        <View type="AngiogramView" port="2" />
        <View type="AngiogramView" port="3" />
        <View type="AngiogramView" port="4" />
        <RepresentationType view="AngiogramView" type="Slice" port="1" />
        <RepresentationType view="AngiogramView" type="Slice" port="2" />
        <RepresentationType view="AngiogramView" type="Slice" port="3" />
        <RepresentationType view="AngiogramView" type="Slice" port="4" />
        <View type="None" port="5" />
        <!-- The pipeline browser's icons: its own 3D-view and spreadsheet icons (it looks one up by
             the hinted view's name otherwise, and has none for an Angiogram View). -->
        <PipelineIcon name="GEOMETRY" port="1" />
        <PipelineIcon name="GEOMETRY" port="2" />
        <PipelineIcon name="GEOMETRY" port="3" />
        <PipelineIcon name="GEOMETRY" port="4" />
        <PipelineIcon name="SpreadSheetView" port="5" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
