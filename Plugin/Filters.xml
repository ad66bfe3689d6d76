<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="GantryTiltCorrection" class="vtkAFGantryTiltCorrection"
                 label="Gantry Tilt Correction">
      <Documentation
        short_help="Puts a gantry-tilted CT/MR stack on a rectilinear grid with its true geometry."
        long_help="Removes the shear of a gantry-tilted slice stack by shifting each slice in its own plane.">
        A tilted gantry turns each slice plane while the couch still steps along the scanner axis,
        so the slice step is not along the slice normal and the stacked volume is sheared (thesis
        4.3.1). This filter takes the step from the input's geometry (the direction matrix's third
        column times the third spacing, as the Medical Volume Reader gives for a tilted DICOM series)
        or from a user-given tilt angle and axis, and resamples every slice in its own plane onto the
        grid with axes (rows, columns, normal) and slice spacing step . normal. No interpolation
        across slices is needed, and a zero tilt is an exact copy.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>A volume (vtkImageData) whose slices are stacked along the table.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to resample.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Interpolation" label="Interpolation" command="SetInterpolation"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Nearest" />
          <Entry value="1" text="Linear" />
          <Entry value="2" text="Cubic B-Spline" />
          <Entry value="3" text="Catmull-Rom" />
          <Entry value="4" text="Windowed Sinc" />
        </EnumerationDomain>
        <Documentation>
          In-plane interpolation of the shifted slices: nearest, linear, cubic B-spline (prefiltered
          so it interpolates; the most accurate cubic), Catmull-Rom (interpolating cubic) or a
          Lanczos windowed sinc (a = 3).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputExtent" label="Output Extent" command="SetOutputExtent"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Keep Grid" />
          <Entry value="1" text="Crop To Data" />
          <Entry value="2" text="Pad To Data" />
        </EnumerationDomain>
        <Documentation>
          Keep the input's in-plane grid (samples no slice covers get the fill value), crop to the
          region every slice covers, or pad to the region any slice covers (nothing is lost).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UserTilt" label="User Tilt" command="SetUserTilt"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Off: take the tilt from the input's geometry. On: the input is stacked as if untilted and
          TiltAngle and TiltAxis give the tilt; its third spacing is the couch step.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TiltAngle" label="Tilt Angle" command="SetTiltAngle"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="-45" max="45" />
        <Documentation>The gantry tilt in degrees, when User Tilt is on.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="UserTilt" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="TiltAxis" label="Tilt Axis" command="SetTiltAxis"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Rows" />
          <Entry value="1" text="Columns" />
        </EnumerationDomain>
        <Documentation>
          The axis the gantry turned about: the rows' direction (the step then leans towards the
          columns' direction) or the columns' direction.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="UserTilt" value="1" />
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="FillWithMinimum" label="Fill With Minimum" command="SetFillWithMinimum"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Give samples no slice covers the input's minimum (air in a CT).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="FillValue" label="Fill Value" command="SetFillValue"
                            number_of_elements="1" default_values="0">
        <Documentation>The value of samples no slice covers, when Fill With Minimum is off.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="IsotropicResample" class="vtkAFIsotropicResample" label="Isotropic Resample">
      <Documentation
        short_help="Resamples a volume to cubic voxels over the same physical extent."
        long_help="Resamples a volume to cubic voxels (tricubic B-spline by default) over the same physical extent.">
        Resamples to cubic voxels of Voxel Size mm (0: the smallest input spacing), centred on the
        input's centre. With the cell convention (a voxel covers half a spacing on each side of its
        centre) an axis of n samples of spacing d gets round(n d / size) voxels, so the physical
        extent is kept to within half a voxel at each end, exactly when n d is a multiple of the
        size. The input's direction must be orthonormal: correct a gantry tilt first. Axes that are
        downsampled are low-passed by the kernel stretched to the new spacing (Anti Alias).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>A volume (vtkImageData) with an orthonormal direction matrix.</Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array to resample.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="VoxelSize" label="Voxel Size" command="SetVoxelSize"
                            number_of_elements="1" default_values="0">
        <Documentation>Edge of the cubic voxels in mm; 0 takes the smallest input spacing.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Interpolation" label="Interpolation" command="SetInterpolation"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Nearest" />
          <Entry value="1" text="Linear" />
          <Entry value="2" text="Cubic B-Spline" />
          <Entry value="3" text="Catmull-Rom" />
          <Entry value="4" text="Windowed Sinc" />
        </EnumerationDomain>
        <Documentation>
          Nearest, linear, tricubic B-spline (prefiltered, so it interpolates), tricubic
          Catmull-Rom, or a Lanczos windowed sinc (a = 3).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AntiAlias" label="Anti Alias" command="SetAntiAlias"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Low-pass axes that are downsampled, so that they do not alias.</Documentation>
      </IntVectorProperty>
      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="LandmarkRegistration" class="vtkAFLandmarkRegistration"
                 label="Landmark Registration">
      <Documentation
        short_help="Registers two labelled point sets: rigid, similarity or affine, with FRE and predicted TRE."
        long_help="Closed-form point-pair (Procrustes) registration with fiducial and target registration errors.">
        Pairs the moving points (Input) with the fixed points by their "Label" point array and fits
        fixed = T(moving) in closed form: rigid or similarity by the SVD of the cross-covariance (a
        reflection is resolved to the nearest proper rotation), affine by least squares. Output 0 is
        a table with one row per pair and its residual (mm), with field data FixedFromMoving (4x4,
        row-major), FRE (RMS residual), FLE (estimated as FRE sqrt(N / (N - 2))) and Scale. Output 1
        holds the optional targets mapped into the fixed space with PredictedTRE, the expected target
        registration error (Fitzpatrick, West and Maurer) of the rigid fit. Collinear points, fewer
        than 3 pairs (4 for affine), coplanar points for affine, or duplicated labels are refused.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>The moving points (the input), with a "Label" string point array.</Documentation>
      </InputProperty>
      <InputProperty name="Fixed" label="Fixed" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>The fixed points, labelled like the moving ones.</Documentation>
      </InputProperty>
      <InputProperty name="Targets" label="Targets" command="SetInputConnection" port_index="2">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>Optional target points in the moving space, for the predicted target error.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Model" label="Model" command="SetModel" number_of_elements="1"
                         default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Rigid" />
          <Entry value="1" text="Similarity" />
          <Entry value="2" text="Affine" />
        </EnumerationDomain>
        <Documentation>Rigid (rotation and translation), similarity (plus isotropic scale) or affine.</Documentation>
      </IntVectorProperty>
      <OutputPort name="Registration" index="0" />
      <OutputPort name="Targets" index="1" />
      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="1" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="ResampleWithTransform" class="vtkAFTransformResample"
                 label="Resample With Transform">
      <Documentation
        short_help="Resamples a moving volume into the fixed volume's grid through an affine transform, so CT and MR overlay."
        long_help="Resamples the moving volume (Input) on the Reference's grid through the inverse of FixedFromMoving (tricubic B-spline by default).">
        Output sample x_f (fixed mm) takes the moving volume's value at x_m = MovingFromFixed x_f,
        where MovingFromFixed is the inverse of the FixedFromMoving matrix (4x4, row-major, mm to
        mm) found in the Transform input's field data (the Landmark Registration's table carries
        it) or given by the Matrix property. The output grid (origin, spacing, dimensions,
        direction) is the Reference's, or the input's when no Reference is connected; the input's
        origin, spacing and direction are respected. The cubic B-spline (default) first turns the
        moving samples into B-spline coefficients (recursive prefilter, mirror boundaries), so it
        interpolates; Catmull-Rom, linear and nearest are also offered. Samples farther than half a
        voxel beyond the moving volume get its minimum, or Outside Value. The output holds float
        scalars named like the input array, and field data MovingFromFixed (the map applied).
        Only affine matrices (last row 0 0 0 1) are accepted; a missing volume, a matrix array that
        is missing or does not hold 16 values, a non-finite or non-invertible matrix, or a
        Reference with zero dimensions or a bad spacing is an error with an empty output.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>
          The moving volume (vtkImageData with one-component point scalars), in its own origin,
          spacing and direction.
        </Documentation>
      </InputProperty>
      <InputProperty name="Reference" label="Reference" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional fixed volume whose grid (origin, spacing, dimensions, direction) the output
          takes; only its geometry is used. Without it the output keeps the input's grid.
        </Documentation>
      </InputProperty>
      <InputProperty name="Transform" label="Transform" command="SetInputConnection" port_index="2">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataObject" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional data whose field data holds the 4x4 row-major FixedFromMoving matrix in the
          array Transform Array Name, for example the Landmark Registration's Registration output.
          Without it the Matrix property is used.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The point array of the moving volume to resample.</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="TransformArrayName" label="Transform Array Name"
                            command="SetTransformArrayName" number_of_elements="1"
                            default_values="FixedFromMoving">
        <Documentation>
          The Transform input's field-data array holding the 4x4 matrix (16 values, row-major);
          FixedFromMoving is the name the Landmark Registration writes.
        </Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="Matrix" label="Matrix" command="SetMatrix" number_of_elements="16"
                            argument_is_array="1"
                            default_values="1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1">
        <Documentation>
          The FixedFromMoving matrix (4x4, row-major, mm to mm) used when no Transform input is
          connected; identity by default.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Invert" label="Invert" command="SetInvert" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Off: the matrix is FixedFromMoving and its inverse maps output (fixed) points into the
          moving volume. On: the matrix is MovingFromFixed and is applied as it is.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Kernel" label="Kernel" command="SetKernel" number_of_elements="1"
                         default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Nearest" />
          <Entry value="1" text="Linear" />
          <Entry value="2" text="Cubic B-Spline" />
          <Entry value="3" text="Catmull-Rom" />
        </EnumerationDomain>
        <Documentation>
          Nearest (for labels), trilinear, tricubic B-spline (prefiltered, so it interpolates; the
          most accurate) or tricubic Catmull-Rom (interpolating cubic, a = -0.5).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FillWithMinimum" label="Fill With Minimum" command="SetFillWithMinimum"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Give samples outside the moving volume its minimum (air in a CT); off: Outside Value.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OutsideValue" label="Outside Value" command="SetOutsideValue"
                            number_of_elements="1" default_values="0">
        <Documentation>
          The value of samples outside the moving volume (beyond half a voxel from its outermost
          samples) when Fill With Minimum is off.
        </Documentation>
      </DoubleVectorProperty>
      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="FrameLocalization" class="vtkAFFrameLocalization" label="Frame Localization">
      <Documentation
        short_help="Gives a CT or MR volume stereotactic frame coordinates from its N-localizer rods."
        long_help="Finds the N-localizer rods in every slice, applies the N-localizer equations and fits the volume-to-frame transform.">
        In each slice the rod sections are found automatically (a histogram threshold for the
        modality, connected components filtered by size and shape, sub-pixel intensity-weighted
        centroids), or taken from picked points on port 1. Three collinear sections spaced like an
        N-localizer of the frame model give, by the ratio along the diagonal rod, one point in frame
        millimetres (thesis 2.3.2); over all slices they fix the frame-from-scanner transform by
        least squares (rigid by default, or similarity or affine) with outlier rejection. Outputs:
        the volume in frame coordinates, every rod section found (Label "localizer/rod", Slice,
        ScannerPosition, ModelPosition, Residual, Used, Excluded: why a section is not used), and a
        table with each slice's residual, sections off their rods and own transform, so that motion
        between slices shows. The transform (FrameFromScanner, 4x4 row-major) and the residuals are
        field data of every output. A fit is refused (an error, empty outputs) unless every
        localizer of the modality is found in the slices that cut it (but for a few), the used
        diagonal sections lie within a rod diameter (RMS) of the model, and the frame lies within 60
        degrees of the model's nominal orientation; the error names another shipped frame model that
        fits the same sections. A section whose parallel-rod sections lie farther from their rods
        than the rod's radius plus the collinearity tolerance is never used.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>
          A CT or MR volume with its true geometry (origin, spacing, direction; a gantry-tilted
          stack may keep its sheared direction). Rods are searched in its slices (third axis).
        </Documentation>
      </InputProperty>
      <InputProperty name="PickedSections" label="Picked Sections" command="SetInputConnection"
                     port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional rod sections picked by hand (scanner millimetres, each on a slice of the
          volume), used instead of the automatic detection for frames it cannot detect.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="FrameModel" label="Frame Model" command="SetFrameModel"
                            number_of_elements="1" default_values="Automatic">
        <StringListDomain name="list">
          <String value="Automatic" />
          <String value="AngioFusionPhantom" />
          <String value="LeksellG" />
          <String value="BRW" />
          <String value="File" />
        </StringListDomain>
        <Documentation>
          The frame imaged: Automatic takes the model named in the volume's field data (the
          Stereotactic Phantom writes it), a model shipped with the plugin by name, or File.
        </Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="FrameModelFile" label="Frame Model File" command="SetFrameModelFile"
                            number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Documentation>A frame model JSON file (see Documentation/FrameModels.md), when Frame Model is File.</Documentation>
        <Hints>
          <FileChooser extensions="json" file_description="AngioFusion frame model" />
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="FrameModel" value="File" />
        </Hints>
      </StringVectorProperty>
      <IntVectorProperty name="Modality" label="Modality" command="SetModality"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="CT" />
          <Entry value="2" text="MR" />
        </EnumerationDomain>
        <Documentation>
          Automatic reads the volume's field data "Modality" (the readers and the phantom write it)
          and otherwise takes CT when the volume reaches below -500. It picks the localizers the
          model lists for that modality and the threshold rule.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="AutomaticThreshold" label="Automatic Threshold"
                         command="SetAutomaticThreshold" number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>
          Choose the rod threshold from the histogram (Otsu): for MR the split between air and the
          rest, for CT the split above the air/tissue split (soft tissue versus bone and metal).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Threshold" label="Threshold" command="SetThreshold"
                            number_of_elements="1" default_values="0">
        <Documentation>Rod threshold in image units (HU for CT), when Automatic Threshold is off.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="AutomaticThreshold" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="TransformModel" label="Transform Model" command="SetTransformModel"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Rigid" />
          <Entry value="1" text="Similarity" />
          <Entry value="2" text="Affine" />
        </EnumerationDomain>
        <Documentation>
          Rigid (6 parameters, the default: a calibrated scanner), similarity (plus one scale, for a
          doubtful pixel size) or affine (12 parameters, for scanner distortion).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RejectOutliers" label="Reject Outliers" command="SetRejectOutliers"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Leave sections whose residual is far above the others out of the fit, and refit.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OutlierFactor" label="Outlier Factor" command="SetOutlierFactor"
                            number_of_elements="1" default_values="4">
        <DoubleRangeDomain name="range" min="1" max="20" />
        <Documentation>
          A section is an outlier when its residual exceeds this many robust standard deviations
          (per axis, from the median residual).
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="RejectOutliers" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="CollinearityTolerance" label="Collinearity Tolerance"
                            command="SetCollinearityTolerance" number_of_elements="1" default_values="1"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="5" />
        <Documentation>
          Largest distance in mm of a diagonal-rod section from the line through the two
          parallel-rod sections of its N-localizer.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaxObliquity" label="Max Obliquity" command="SetMaxObliquity"
                            number_of_elements="1" default_values="45" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="1" max="79" />
        <Documentation>Largest angle in degrees between the localizer rods and the slice normal.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OutputGeometry" label="Output Geometry" command="SetOutputGeometry"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Rewrite Geometry" />
          <Entry value="1" text="Resample To Frame Axes" />
        </EnumerationDomain>
        <Documentation>
          Rewrite Geometry keeps the voxels and writes the frame's origin, spacing and direction (no
          interpolation). Resample To Frame Axes resamples (cubic B-spline) onto a grid aligned with
          the frame axes covering the model's localizers plus 10 mm; it needs the model by name or file.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OutputSpacing" label="Output Spacing" command="SetOutputSpacing"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Voxel size in mm of the frame-axes grid; 0 takes the smallest input spacing.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="OutputGeometry" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <StringVectorProperty name="LocalizationInfo" label="Localization" command="GetLocalizationInfo"
                            information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper />
        <Documentation>
          The last localisation: model, modality and threshold, sections used per localizer,
          outliers, residuals (mm) and warnings.
        </Documentation>
      </StringVectorProperty>
      <OutputPort name="Volume" index="0" />
      <OutputPort name="Rod Sections" index="1" />
      <OutputPort name="Slices" index="2" />
      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <View type="RenderView" port="1" />
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
      </Hints>
    </SourceProxy>

  </ProxyGroup>
</ServerManagerConfiguration>
