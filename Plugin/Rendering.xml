<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="PerspectivePyramid" class="vtkAFPerspectivePyramid" label="Perspective Pyramid">
      <Documentation
        short_help="Warps a volume into the perspective viewing pyramid of an angiogram's camera."
        long_help="Resamples a volume so that compositing along the pyramid's third axis reproduces the angiogram's perspective projection exactly.">
        Sample (i, j, k) of the output lies on the ray of detector pixel (u, v) = (i, j), at the
        depth of slice k in front of the X-ray source (k = 0 the farthest). Each slice is the
        volume resampled once, from its own voxels, on the pixel grid scaled to that depth: the
        thesis's differential scaling of view-aligned slices, for any camera (skew, aspect, mirrored
        images). Only the pixels the volume covers and its depth range are kept. Where a pixel or
        the slice step is coarser than a voxel, the volume is low-passed first. The camera (its
        normalised ProjectionMatrix, ImageSize, PyramidDepths) travels in the output's field data,
        so the rendering filters need no other input.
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
          The volume in the camera's coordinates (frame mm: the Frame Localization output), with
          one-component point scalars.
        </Documentation>
      </InputProperty>
      <InputProperty name="Camera" label="Camera" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataObject" />
        </DataTypeDomain>
        <Documentation>
          The view's camera: Angiogram Camera's Camera table (or Geometry output), or an angiogram
          whose field data carries ProjectionMatrix.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The volume's array to warp.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ImageSize" label="Image Size" command="SetImageSize"
                         number_of_elements="2" default_values="0 0">
        <IntRangeDomain name="range" min="0 0" />
        <Documentation>Detector width and height in pixels; 0 0 takes them from the camera.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Interpolation" label="Interpolation" command="SetInterpolation"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Nearest" />
          <Entry value="1" text="Linear" />
          <Entry value="2" text="Cubic B-Spline" />
          <Entry value="3" text="Catmull-Rom" />
        </EnumerationDomain>
        <Documentation>
          The kernel of the one resampling: trilinear, or tricubic (cubic B-spline through its
          prefilter, which interpolates the samples; Catmull-Rom).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SliceSpacing" label="Slice Spacing" command="SetSliceSpacing"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Depth step between slices along the principal ray, mm; 0 takes the volume's smallest voxel spacing.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="DepthRange" label="Depth Range" command="SetDepthRange"
                            number_of_elements="2" default_values="0 0" panel_visibility="advanced">
        <Documentation>Near and far depth in mm in front of the source; 0 0 covers the volume.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Antialiasing" label="Antialiasing" command="SetAntialiasing"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="Gaussian" />
          <Entry value="2" text="Supersampled" />
        </EnumerationDomain>
        <Documentation>
          How pixels coarse against the voxels are kept from aliasing. Supersampled (default): where
          a pixel's footprint passes 0.89 voxels, each slice is sampled at half-pixel steps and
          filtered with the pixel tent; the PSF stays within 1.3 px FWHM and a single voxel's
          centroid within 0.09 px of P X. Gaussian: the volume is low-passed to a blur of 0.7
          footprints once a footprint passes 0.58 voxels; centroids within 0.04 px, PSF 1.6 px.
          Neither low-passes along the rays: with slices farther apart than a voxel that only made
          the image less accurate.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="PixelStep" label="Pixel Step" command="SetPixelStep"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="0" max="64" />
        <Documentation>
          Detector pixels per pyramid column and row: 1 samples every pixel; s samples every s-th,
          s^2 times fewer samples, and Over Projection interpolates the rendering back onto every
          pixel (worth it where the pixels are much finer than the voxels); 0 picks the largest step
          that needs no low-pass.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="VolumeEdges" label="Volume Edges" command="SetVolumeEdges"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Voxel Faces" />
          <Entry value="1" text="Outer Sample Centres" />
        </EnumerationDomain>
        <Documentation>
          Where the volume ends: at its voxels' outer faces (each sample a cell one spacing wide, so
          n slices are n spacings thick), or at its outermost sample centres (n - 1 spacings, as
          ParaView's own volume mappers and the data's bounds have it). Only a volume cut through
          its subject, such as a CT slab ending inside the head, shows the difference.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FillWithMinimum" label="Fill With Minimum" command="SetFillWithMinimum"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Samples outside the volume take its minimum (air); off: Outside Value.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OutsideValue" label="Outside Value" command="SetOutsideValue"
                            number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>Value of samples outside the volume when Fill With Minimum is off.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="FillWithMinimum" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Feather" label="Feather" command="SetFeather"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          FWHM (mm) of a Gaussian the volume is blurred with before the warp: warp a label mask with
          a feather to use it as a soft-edged matte (Over Projection's Mask input).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumSlices" label="Maximum Slices" command="SetMaximumSlices"
                         number_of_elements="1" default_values="4096" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2" />
        <Documentation>A pyramid needing more slices is refused (memory guard).</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
      </Hints>
    </SourceProxy>
    <SourceProxy name="OverProjection" class="vtkAFOverProjection" label="Over Projection">
      <Documentation
        short_help="Composites a perspective pyramid into the angiogram's pixel grid with the over operator."
        long_help="Renders a Perspective Pyramid output exactly in the angiogram's perspective: additive (a radiograph), opacity, colour-opacity, gradient or shaded compositing.">
        The pyramid's slices are composited along the depth axis with premultiplied colour and the
        "over" operator (evaluated front to back, with early ray termination), the opacity corrected
        for each ray's segment length. Additive gives the line integral of the scalar (one
        component, like a radiograph); Opacity Only the accumulated opacity; Colour Opacity the
        classified colour; Gradient weights the opacity by the surface strength |grad f| (the
        boundaries show); Shaded lights the colour (ambient, diffuse, specular; the light at the
        viewer by default), the normals from gradients of the original data. Classification uses
        ParaView's colour and opacity transfer functions. A plane, sphere or box matte keeps its inside
        or outside, feathered; depth cueing darkens with depth. The output is a 2D float image in
        angiogram pixels (RGBA premultiplied, or one component for Additive), the camera in its
        field data. Changing anything here does not warp the volume again.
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
        <Documentation>A Perspective Pyramid output.</Documentation>
      </InputProperty>
      <InputProperty name="Mask" label="Mask" command="SetInputConnection" port_index="1">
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
          Optional: a mask volume (0..1, e.g. a label mask) warped by the same camera with
          Perspective Pyramid, its Feather giving the Gaussian edge; used with Mask Mode.
        </Documentation>
      </InputProperty>
      <InputProperty name="SecondVariable" label="Second Variable" command="SetInputConnection" port_index="2">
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
          Optional: a second volume of the same subject (a T2-weighted MR beside a T1-weighted
          one, registered to it) warped by the same camera with the same Perspective Pyramid
          settings; used by the Two-Variable Materials classification.
        </Documentation>
      </InputProperty>
      <InputProperty name="SourceVolume" label="Source Volume" command="SetInputConnection" port_index="3">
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
          Optional: the volume the pyramid was warped from (the Perspective Pyramid's Input). When
          it is connected, the Gradient and Shaded modes take their gradients from it (central
          differences on its own grid, interpolated trilinearly at each sample) instead of from
          differences of the pyramid's slices; those mix a secant along the ray with local
          derivatives across it and draw dark contour lines where an opaque surface crosses a
          slice. Its grid must be the one the pyramid records.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The pyramid's array to classify.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Mode" label="Mode" command="SetMode" number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Additive" />
          <Entry value="1" text="Opacity Only" />
          <Entry value="2" text="Colour Opacity" />
          <Entry value="3" text="Gradient" />
          <Entry value="4" text="Shaded" />
        </EnumerationDomain>
        <Documentation>
          Additive: the line integral of the scalar (plus Additive Offset), like a radiograph.
          Opacity Only: the accumulated opacity as grey. Colour Opacity: premultiplied RGBA.
          Gradient: opacity weighted by the gradient magnitude. Shaded: lit colour.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Classification" label="Classification" command="SetClassification"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Transfer Functions" />
          <Entry value="1" text="Materials" />
          <Entry value="2" text="Two-Variable Materials" />
        </EnumerationDomain>
        <Documentation>
          ParaView's colour and opacity maps, or material fractions: between two materials of
          neighbouring values a sample is their mixture (partial volume), its colour the
          opacity-weighted mixture of theirs. Two-Variable Materials classify the pair (this
          pyramid, Second Variable) by material centres in that plane (T1 and T2 MR).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Materials" label="Materials" command="AddMaterial"
                            clean_command="RemoveAllMaterials" repeat_command="1"
                            number_of_elements_per_command="5" number_of_elements="20"
                            default_values="-1000 0 0 0 0 -100 1 0.9 0.5 0.005 40 0.8 0.2 0.1 0.01 1000 1 1 1 0.3">
        <Documentation>
          Materials: value, red, green, blue, opacity (per unit distance) each; the default is CT
          air, fat, soft tissue and bone in HU.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Classification" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Materials2" label="Two-Variable Materials" command="AddMaterial2"
                            clean_command="RemoveAllMaterials2" repeat_command="1"
                            number_of_elements_per_command="6" number_of_elements="30"
                            default_values="0 0 0 0 0 0 40 200 0.2 0.4 1 0.002 100 120 0.8 0.4 0.3 0.01 150 90 1 0.9 0.8 0.02 230 150 1 1 0.6 0.05">
        <Documentation>
          Two-variable materials: centre (first value, second value), red, green, blue, opacity
          (per unit distance) each. A sample inside a triangle of centres (Delaunay, in the
          rectangle of the centres scaled to a square) mixes its three materials by barycentric
          fractions, one outside mixes the two of the nearest chord. The default is a T1/T2 pair
          on 0..255: background, CSF, grey matter, white matter, fat.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Classification" value="2" />
        </Hints>
      </DoubleVectorProperty>
      <ProxyProperty name="ColorTransferFunction" label="Color Transfer Function"
                     command="SetColorTransferFunction">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables" />
        </ProxyGroupDomain>
        <Documentation>ParaView's colour map (GetColorTransferFunction); none: a grey ramp over the data range.</Documentation>
      </ProxyProperty>
      <ProxyProperty name="OpacityTransferFunction" label="Opacity Transfer Function"
                     command="SetOpacityTransferFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions" />
        </ProxyGroupDomain>
        <Documentation>ParaView's opacity map (GetOpacityTransferFunction); none: a linear ramp over the range.</Documentation>
      </ProxyProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance" label="Scalar Opacity Unit Distance"
                            command="SetScalarOpacityUnitDistance" number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0.001" />
        <Documentation>The length in mm the opacity values refer to.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="TableSize" label="Table Size" command="SetTableSize"
                         number_of_elements="1" default_values="1024" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2" max="65536" />
        <Documentation>Entries of the classification table sampled from the transfer functions or the materials (2 to 65536). A two-variable table has min(Table Size, 512) entries a side, at most 512 x 512 (65536 x 65536 would take 103 GB).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AdditiveOffset" label="Additive Offset" command="SetAdditiveOffset"
                            number_of_elements="1" default_values="0">
        <Documentation>Added to the scalar before integrating in the Additive mode (1000 for CT in HU: water-relative attenuation).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Mode" value="0" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="GradientScale" label="Gradient Scale" command="SetGradientScale"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Gradient mode: the gradient magnitude (units/mm) at full strength; 0 takes half the largest.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Mode" value="3" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Ambient" label="Ambient" command="SetAmbient" number_of_elements="1" default_values="0.25">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shaded mode: ambient light.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" label="Diffuse" command="SetDiffuse" number_of_elements="1" default_values="0.75">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shaded mode: diffuse reflection.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" label="Specular" command="SetSpecular" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Shaded mode: specular reflection.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" label="Specular Power" command="SetSpecularPower"
                            number_of_elements="1" default_values="20" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="128" />
        <Documentation>Shaded mode: specular exponent.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LightAtViewer" label="Light At Viewer" command="SetLightAtViewer"
                         number_of_elements="1" default_values="1">
        <BooleanDomain name="bool" />
        <Documentation>Shaded mode: a light along every ray, at the X-ray source.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LightDirections" label="Light Directions" command="AddLightDirection"
                            clean_command="RemoveAllLightDirections" repeat_command="1"
                            number_of_elements_per_command="3" number_of_elements="0"
                            panel_visibility="advanced">
        <Documentation>Shaded mode: more directional lights, three values each (frame axes, towards the light).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MatteMode" label="Matte" command="SetMatteMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="In" />
          <Entry value="2" text="Out" />
        </EnumerationDomain>
        <Documentation>Keep the inside (In) or the outside (Out) of the Matte Shape.</Documentation>
      </IntVectorProperty>
      <ProxyProperty name="MatteShape" label="Matte Shape" command="SetMatte">
        <ProxyListDomain name="proxy_list">
          <Proxy group="implicit_functions" name="Plane" />
          <Proxy group="implicit_functions" name="Sphere" />
          <Proxy group="implicit_functions" name="Box" />
        </ProxyListDomain>
        <Documentation>The matte: a plane (its inside is the side away from the normal), a sphere, or a box (placed by its position, rotation and length), in frame mm.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="MatteMode" value="0" inverse="1" />
        </Hints>
      </ProxyProperty>
      <DoubleVectorProperty name="MatteFeather" label="Matte Feather" command="SetMatteFeather"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Width (FWHM, mm) of the matte's Gaussian edge; 0 is sharp.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="MatteMode" value="0" inverse="1" />
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaskMode" label="Mask Mode" command="SetMaskMode" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="In" />
          <Entry value="2" text="Out" />
        </EnumerationDomain>
        <Documentation>Keep where the Mask is 1 (In) or 0 (Out): the extinction is multiplied by the mask or its complement.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="DepthCueing" label="Depth Cueing" command="SetDepthCueing"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>The colour falls by this fraction from the near to the far end of the pyramid.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Preintegrated" label="Preintegrated" command="SetPreintegrated"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Classify each segment between two slices as a whole, the scalar linear along it, instead
          of each slice at its sample: for transfer functions with peaks or steps narrower than
          the scalar's change from one slice to the next.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
        <!-- An image in the angiogram's pixels: shown in a view of its own. -->
        <View type="AngiogramView" port="0" />
        <RepresentationType view="AngiogramView" type="Slice" port="0" />
        <!-- Its active scalars (RenderingRGBA) are its colours: shown in true colour. -->
        <Representation view="AngiogramView" type="AFTrueColourImageRepresentation" port="0" />
        <PipelineIcon name="GEOMETRY" port="0" />
      </Hints>
    </SourceProxy>
    <SourceProxy name="AngiogramFusion" class="vtkAFAngiogramFusion" label="Angiogram Fusion">
      <Documentation
        short_help="Lays an angiogram and its matched rendering together, for one view or a stereo pair."
        long_help="Fuses angiograms with their Over Projection renderings: blend, colour channels or coloured vessels, and stereo pairs side by side, cross-eyed or as a red-cyan anaglyph.">
        Blend lays the premultiplied rendering over the angiogram's grey (windowed to its 1st..99th
        percentile unless a window is given); Colour Channels puts the rendering's luminance in red
        and the angiogram in green and blue; Vessels In Colour shows the rendering with the
        subtracted vessels laid over it in a colour. With two views (left and right, in that order
        on both inputs) the stereo mode puts them side by side, cross-eyed (right first) or in a
        red-cyan anaglyph. The output is RGB: float "Fused" and unsigned char "FusedRGB" (shown in
        true colour after Apply, in an Angiogram View of its own, and what image writers save).
      </Documentation>
      <InputProperty name="Input" command="AddInputConnection" clean_command="RemoveAllAngiograms"
                     multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <Documentation>The angiogram, or the left and right angiograms of a stereo pair.</Documentation>
      </InputProperty>
      <InputProperty name="Rendering" label="Rendering" command="AddInputConnection"
                     clean_command="RemoveAllRenderings" port_index="1" multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <Documentation>The Over Projection of each view, in the order of the angiograms.</Documentation>
      </InputProperty>
      <IntVectorProperty name="FusionMode" label="Fusion Mode" command="SetFusionMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Blend" />
          <Entry value="1" text="Colour Channels" />
          <Entry value="2" text="Vessels In Colour" />
        </EnumerationDomain>
        <Documentation>How the angiogram and the rendering of each view are put together.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="StereoMode" label="Stereo Mode" command="SetStereoMode"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="None" />
          <Entry value="1" text="Side By Side" />
          <Entry value="2" text="Cross-Eyed" />
          <Entry value="3" text="Anaglyph" />
        </EnumerationDomain>
        <Documentation>With two views: left | right, right | left (cross-eyed viewing), or red (left) and cyan (right).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="RenderingWeight" label="Rendering Weight" command="SetRenderingWeight"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1" />
        <Documentation>Blend: how much of the rendering lies over the angiogram.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="AngiogramWindow" label="Angiogram Window" command="SetAngiogramWindow"
                            number_of_elements="2" default_values="0 0">
        <Documentation>Level and width of the angiogram's grey; width 0 spans its 1st to 99th percentile.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="InvertAngiogram" label="Invert Angiogram" command="SetInvertAngiogram"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Show high values dark (a radiograph's look for line-integral images).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="AngiogramArray" label="Angiogram Array" command="SetAngiogramArray"
                            number_of_elements="1" default_values="Unsubtracted">
        <Documentation>The angiogram's point array shown (else its active scalars).</Documentation>
      </StringVectorProperty>
      <StringVectorProperty name="VesselArray" label="Vessel Array" command="SetVesselArray"
                            number_of_elements="1" default_values="Subtracted">
        <Documentation>Vessels In Colour: the angiogram's subtracted array.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="VesselColour" label="Vessel Colour" command="SetVesselColour"
                            number_of_elements="3" default_values="1 0.15 0.1">
        <DoubleRangeDomain name="range" min="0 0 0" max="1 1 1" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="FusionMode" value="2" />
        </Hints>
        <Documentation>Vessels In Colour: the vessels' colour.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
        <!-- An image in the angiogram's pixels: shown in a view of its own. -->
        <View type="AngiogramView" port="0" />
        <RepresentationType view="AngiogramView" type="Slice" port="0" />
        <!-- Its active scalars are its colours: shown in true colour (Map Scalars off). -->
        <Representation view="AngiogramView" type="AFTrueColourImageRepresentation" port="0" />
        <PipelineIcon name="GEOMETRY" port="0" />
      </Hints>
    </SourceProxy>
    <SourceProxy name="RenderingPSF" class="vtkAFRenderingPSF" label="Rendering PSF">
      <Documentation
        short_help="Measures the point spread and modulation transfer functions of the rendering."
        long_help="The thesis's chapter 5 experiments with AngioFusion's renderer: single voxels at random positions rendered Additive through a given geometry, the 2D PSF, FWHM and FWTM, the MTF from the PSF and from random fields, and the widths against a turn of 0 to 90 degrees.">
        Single voxels of 1 at random sub-voxel positions around Centre are warped by the
        Perspective Pyramid and composited in the Additive mode through the camera on the input
        (an Angiogram Camera output, or an angiogram carrying its ProjectionMatrix) or, without one,
        through a camera SourceDistance mm away looking along +z with one voxel spanning
        PixelsPerVoxel pixels (the thesis measures at one pixel per voxel). Every rendered pixel is
        a sample of the PSF at its offset from the voxel centre's exact projection; the samples are
        binned Oversampling times finer than the pixels. Outputs: the 2D PSF (image, peak 1), its
        profiles through the centre, the 2D MTF (image) from the PSF and from the projection of
        random fields (a plane of random voxels facing the camera), the MTF profiles, the widths
        against the turn about the SweepAxis from 0 to 90 degrees in 1 degree steps, and a summary
        (FWHM and FWTM, direct and by a Gaussian fit, the 3 dB points, and how far each voxel's
        centroid lies from P X: RMS and largest). Show the tables in a Line
        Chart View and the images in a Render View (Slice).
      </Documentation>
      <InputProperty name="Camera" label="Camera" command="SetInputConnection" port_index="0"
                     clean_command="RemoveAllInputs">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkTable" />
          <DataType value="vtkImageData" />
        </DataTypeDomain>
        <Hints>
          <Optional />
        </Hints>
        <Documentation>
          Optional: the camera to measure through (Angiogram Camera's Camera output, or an angiogram
          with its ProjectionMatrix). Without it (in Python, Camera=None) a built-in camera looks
          along +z from SourceDistance mm.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="Centre" label="Centre" command="SetCentre" number_of_elements="3"
                            default_values="0 0 0">
        <Documentation>Where the voxels are placed, frame mm (in front of the camera).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="VoxelSpacing" label="Voxel Spacing" command="SetVoxelSpacing"
                            number_of_elements="3" default_values="1 1 1">
        <DoubleRangeDomain name="range" min="0 0 0" />
        <Documentation>The voxel grid's spacing, mm.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Rotation" label="Rotation" command="SetRotation" number_of_elements="3"
                            default_values="0 0 0">
        <Documentation>
          The voxel grid turned about the camera's u (image right), v (image down) and viewing axes,
          degrees, in that order; 0 0 0 puts the grid's axes along them.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SourceDistance" label="Source Distance" command="SetSourceDistance"
                            number_of_elements="1" default_values="750">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Built-in camera (no Camera input): the X-ray source's distance from Centre, mm.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PixelsPerVoxel" label="Pixels Per Voxel" command="SetPixelsPerVoxel"
                            number_of_elements="1" default_values="1">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Built-in camera: how many pixels one voxel spans at Centre (the thesis: 1).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Interpolation" label="Interpolation" command="SetInterpolation"
                         number_of_elements="1" default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Nearest" />
          <Entry value="1" text="Linear" />
          <Entry value="2" text="Cubic B-Spline" />
          <Entry value="3" text="Catmull-Rom" />
        </EnumerationDomain>
        <Documentation>The Perspective Pyramid's kernel.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SliceSpacing" label="Slice Spacing" command="SetSliceSpacing"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>The pyramid's slice spacing, mm; 0: the smallest voxel spacing (its default).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Antialiasing" label="Antialiasing" command="SetAntialiasing"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="Gaussian" />
          <Entry value="2" text="Supersampled" />
        </EnumerationDomain>
        <Documentation>
          The pyramid's antialiasing (Perspective Pyramid). Supersampled (default): FWHM within
          1.3 px from one pixel per voxel up. Gaussian: centroids first, about 1.6 px at one pixel
          per voxel. Off: 1.0-1.2 px, a single voxel's centroid up to 0.14 px off.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfVoxels" label="Number Of Voxels" command="SetNumberOfVoxels"
                         number_of_elements="1" default_values="200">
        <IntRangeDomain name="range" min="1" max="100000" />
        <Documentation>Single voxels averaged into the PSF.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfFields" label="Number Of Fields" command="SetNumberOfFields"
                         number_of_elements="1" default_values="32">
        <IntRangeDomain name="range" min="0" max="1000" />
        <Documentation>Random fields for the MTF of their projection (the thesis: 32); 0 skips them.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FieldSize" label="Field Size" command="SetFieldSize" number_of_elements="1"
                         default_values="64" panel_visibility="advanced">
        <IntRangeDomain name="range" min="8" max="512" />
        <Documentation>The random fields' analysis window, pixels (Hann-weighted).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Oversampling" label="Oversampling" command="SetOversampling"
                         number_of_elements="1" default_values="4" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="16" />
        <Documentation>PSF bins per pixel.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Radius" label="Radius" command="SetRadius" number_of_elements="1"
                         default_values="4" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="32" />
        <Documentation>Half size of the PSF image, pixels.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="FrequencySteps" label="Frequency Steps" command="SetFrequencySteps"
                         number_of_elements="1" default_values="32" panel_visibility="advanced">
        <IntRangeDomain name="range" min="2" max="256" />
        <Documentation>MTF samples from 0 to 0.5 cycles/pixel.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SweepAxis" label="Sweep Axis" command="SetSweepAxis" number_of_elements="1"
                         default_values="1">
        <EnumerationDomain name="enum">
          <Entry value="-1" text="None" />
          <Entry value="0" text="u" />
          <Entry value="1" text="v" />
          <Entry value="2" text="Viewing" />
        </EnumerationDomain>
        <Documentation>
          The widths against a turn of 0 to 90 degrees (1 degree steps) about this camera axis, on
          top of Rotation (the thesis's Fig. 5.6 turns about v).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SweepVoxels" label="Sweep Voxels" command="SetSweepVoxels"
                         number_of_elements="1" default_values="48" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="10000" />
        <Documentation>Voxels per angle of the sweep.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RandomSeed" label="Random Seed" command="SetRandomSeed"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <Documentation>Seed of the voxels' positions and the fields' values.</Documentation>
      </IntVectorProperty>
      <OutputPort name="PSF" index="0" />
      <OutputPort name="PSF Profiles" index="1" />
      <OutputPort name="MTF" index="2" />
      <OutputPort name="MTF Profiles" index="3" />
      <OutputPort name="Widths By Angle" index="4" />
      <OutputPort name="Summary" index="5" />
      <Hints>
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
