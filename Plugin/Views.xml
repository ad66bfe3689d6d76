<ServerManagerConfiguration>
  <ProxyGroup name="views">
    <!-- A render view type of its own, so that the display hints of the sources and filters whose
         outputs are images in pixels (an angiogram, a rendering in its pixels) put each output in
         a view of its own: ParaView 5.11 shows an output in the current view when the hinted view
         type is the current view's (vtkSMParaViewPipelineControllerWithRendering), and creates a
         new view otherwise. -->
    <RenderViewProxy name="AngiogramView" class="vtkPVRenderView" label="Angiogram View"
                     processes="client|renderserver|dataserver"
                     base_proxygroup="views" base_proxyname="RenderView">
      <Documentation>
        A render view for an image in pixel coordinates (u, v): an angiogram, its matched
        rendering or their fusion, one to a view. It is ParaView's render view, in its 2D
        interaction mode (parallel projection, pan and zoom) and without the orientation axes; the
        image lies in the plane z = 0, seen from +z.
      </Documentation>
      <IntVectorProperty name="InteractionMode" command="SetInteractionMode" default_values="1"
                         number_of_elements="1" panel_visibility="never" state_ignored="1"
                         override="1">
        <EnumerationDomain name="enum">
          <Entry text="3D" value="0" />
          <Entry text="2D" value="1" />
          <Entry text="Selection" value="2" />
        </EnumerationDomain>
        <Documentation>How the mouse moves the camera: 2D (the default here: pan and zoom over the
        image, parallel projection), 3D or Selection.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CameraParallelProjection" command="SetParallelProjection"
                         default_values="1" ignore_synchronization="1" number_of_elements="1"
                         override="1">
        <BooleanDomain name="bool" />
        <Documentation>Parallel projection (on by default here, as the 2D interaction mode draws an
        image; kept in saved states, so that a reloaded view shows the image as it was).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OrientationAxesVisibility" command="SetOrientationAxesVisibility"
                         default_values="0" number_of_elements="1" override="1">
        <BooleanDomain name="bool" />
        <Documentation>Show the axes of the viewing direction (off by default: an image in pixels
        has no anatomical orientation to show).</Documentation>
      </IntVectorProperty>
    </RenderViewProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
