<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- ParaView's image representation under a name of its own, so that a colour image (Angiogram
         Fusion's, Over Projection's) gets its own defaults (Plugin/vtkAFDisplayDefaults.cxx: Map Scalars off, shown
         in true colour) without changing those of every other image. -->
    <PVRepresentationProxy name="AFTrueColourImageRepresentation" class="vtkPVCompositeRepresentation"
                           processes="client|renderserver|dataserver"
                           base_proxygroup="representations" base_proxyname="UniformGridRepresentation">
      <Documentation>
        An image whose active scalars are its colours (unsigned char RGB or RGBA): ParaView's image
        representation with Map Scalars off, so that the pixels show in their own colours.
      </Documentation>
    </PVRepresentationProxy>
    <RepresentationProxy name="AFOverCompositeRepresentation" class="vtkAFOverCompositeRepresentation"
                         processes="client|renderserver|dataserver"
                         base_proxygroup="representations" base_proxyname="UniformGridVolumeRepresentation">
      <Documentation>
        A Perspective Pyramid shown as its over-operator composite in the angiogram's pixel plane:
        the volume in exactly the angiogram's perspective, registered with the angiogram shown as an
        image in the same view. Uses the colour map, the opacity map, the unit distance and the
        lighting of the Volume representation.
      </Documentation>
      <IntVectorProperty name="CompositeMode" label="Composite Mode" command="SetCompositeMode"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Additive" />
          <Entry value="1" text="Opacity Only" />
          <Entry value="2" text="Colour Opacity" />
          <Entry value="3" text="Gradient" />
          <Entry value="4" text="Shaded" />
        </EnumerationDomain>
        <Documentation>How the pyramid's slices are composited (as Over Projection's Mode). Additive integrates the scalar above the colour map's lowest value (a CT mapped from -1000 HU: HU + 1000, a radiograph) and shows each ray against the largest finite one.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ImageOffset" label="Image Offset" command="SetImageOffset"
                            number_of_elements="1" default_values="0.5" panel_visibility="advanced">
        <Documentation>z of the drawn composite in pixel units: in front of an angiogram at z = 0.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Preintegrated" label="Preintegrated" command="SetPreintegrated"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Classify each segment between two slices as a whole (as Over Projection's Preintegrated): for transfer functions narrower than a slice's change of the scalar.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompositePixelStep" label="Composite Pixel Step" command="SetPixelStep"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="0" max="64" />
        <Documentation>For a volume composited in the view's own camera: view pixels per ray (as Perspective Pyramid's Pixel Step; 0 automatic). 2 or 3 keeps interaction fluid in a large view.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompositeAntialiasing" label="Composite Antialiasing" command="SetAntialiasing"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Off" />
          <Entry value="1" text="Gaussian" />
          <Entry value="2" text="Supersampled" />
        </EnumerationDomain>
        <Documentation>For a volume composited in the view's own camera: its pyramid's antialiasing where the view's pixels (times the pixel step) are as coarse as the voxels (as Perspective Pyramid's Antialiasing). Off (the default) renders by ray marching, the fastest path: a render view frames a volume at about a view pixel per voxel or finer, where antialiasing changes the picture little at several times the time. Supersampled keeps the PSF within 1.3 px at four times the warp's samples where it acts; Gaussian keeps small objects' positions. Interactive renders and Additive are never antialiased (for a line integral the low-pass only blurs).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CompositeVolumeEdges" label="Composite Volume Edges" command="SetVolumeEdges"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Voxel Faces" />
          <Entry value="1" text="Outer Sample Centres" />
        </EnumerationDomain>
        <Documentation>For a volume composited in the view's own camera: where it ends (as Perspective Pyramid's Volume Edges). Outer Sample Centres (the default) is where ParaView's own volume mappers and the data's bounds end it, so a CT cut through the head shows its cut face where the Volume representation and the outline draw it; Voxel Faces adds half a voxel beyond. A Perspective Pyramid input keeps its own.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InteractiveFrameBudget" label="Interactive Frame Budget" command="SetInteractiveFrameBudget"
                            number_of_elements="1" default_values="50">
        <DoubleRangeDomain name="range" min="0" max="1000" />
        <Documentation>For a volume composited in the view's own camera: the time an interactive render (while the camera is dragged) may take, in ms, ParaView's drawing of the frame included. Such a render is marched without antialiasing at the finest pixel step (at least Composite Pixel Step) that, with slices up to twice as far apart, the last marched frame's cost and the last drawing's time say fits, and at the slice spacing that then just fits; during a drag each frame's whole time (from one interactive frame to the next) corrects the next one's sampling, and the first frame of a drag counts what coarse rays cost more per sample than a still frame's; still renders are full quality. 0 renders interactive frames at full quality.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LastRenderPath" command="GetLastRenderPath" information_only="1"
                         number_of_elements="1" default_values="-1" panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>How the last view in the view's own camera was made: 1 by ray marching (the fused path), 0 by warping the pyramid, -1 none yet.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="LastPixelStep" command="GetLastPixelStep" information_only="1"
                         number_of_elements="1" default_values="0" panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>The pixel step of the last view in the view's own camera (coarser during interaction).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LastSliceFactor" command="GetLastSliceFactor" information_only="1"
                            number_of_elements="1" default_values="1" panel_visibility="never">
        <SimpleDoubleInformationHelper />
        <Documentation>The slice spacing of the last view in the view's own camera over the volume's smallest spacing: 1 for a still render, up to 2 during interaction.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="LastMarchRanks" command="GetLastMarchRanks" information_only="1"
                         number_of_elements="1" default_values="0" panel_visibility="never">
        <SimpleIntInformationHelper />
        <Documentation>In a parallel run (pvbatch or pvserver on several MPI ranks): how many ranks shared the last marched view, each marching a depth segment of every ray; 0 when none was shared (one process, or a view that warped the pyramid).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="LastMarchSamples" command="GetLastMarchSamples" information_only="1"
                            number_of_elements="1" default_values="0" panel_visibility="never">
        <SimpleDoubleInformationHelper />
        <Documentation>The samples all ranks interpolated for the last shared marched view (0 when none was shared).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="LastLocalMarchSamples" command="GetLastLocalMarchSamples" information_only="1"
                            number_of_elements="1" default_values="0" panel_visibility="never">
        <SimpleDoubleInformationHelper />
        <Documentation>The samples the first rank (or the only process) interpolated for the last marched view.</Documentation>
      </DoubleVectorProperty>
    </RepresentationProxy>

    <Extension name="UniformGridRepresentation">
      <RepresentationType subproxy="OverCompositeRepresentation" text="Over Composite" />
      <SubProxy>
        <Proxy name="OverCompositeRepresentation" proxygroup="representations"
               proxyname="AFOverCompositeRepresentation" />
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input" />
          <Exception name="Visibility" />
          <Exception name="Representation" />
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Over Composite">
            <Property name="CompositeMode" />
            <Property name="ImageOffset" />
            <Property name="Preintegrated" />
            <Property name="CompositePixelStep" />
            <Property name="CompositeAntialiasing" />
            <Property name="CompositeVolumeEdges" />
            <Property name="InteractiveFrameBudget" />
            <Property name="LastRenderPath" />
            <Property name="LastPixelStep" />
            <Property name="LastSliceFactor" />
            <Property name="LastMarchRanks" />
            <Property name="LastMarchSamples" />
            <Property name="LastLocalMarchSamples" />
          </PropertyGroup>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
