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
        <ShowInMenu category="Stereotaxy" />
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
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
