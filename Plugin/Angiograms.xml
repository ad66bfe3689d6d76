<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="AngiogramFiducialDetection" class="vtkAFAngiogramFiducialDetection"
                 label="Angiogram Fiducial Detection">
      <Documentation
        short_help="Finds the steel pellets of the frame's DSA plates in an angiogram and labels them with the frame model's pellets."
        long_help="Detects the marker pellets of an unsubtracted angiogram to sub-pixel accuracy, labels them by the frame model and verifies the labelling with a DLT projection.">
        Blobs of the pellets' expected image size (the model's pellet diameter times a
        magnification of 1 to 2 over the detector pixel spacing) are found with a scale-normalised
        Laplacian of Gaussian; each is measured by the centroid of its background-subtracted
        intensity (the background fitted around it as a profile across one direction, which follows
        bone and skin edges), with a confidence from its contrast-to-noise ratio and roundness. The
        blobs are labelled with the pellets of the image's view: four blobs in convex position are
        taken as one plate's corners (every rotation and direction), two more fix the rest of the
        projection, every pellet is predicted and matched, and the best hypotheses are verified with
        the normalised DLT over all their pairs. The labelling with the most pellets within Match
        Tolerance, then the smallest residual, is kept; extra blobs (other metal, vessel crossings,
        noise) and one missing pellet are tolerated, and mirrored or rotated images are fitted by the
        DLT. A frame with symmetric plates fits several labellings equally well: the orientation
        prior chooses. Output: one vertex per blob at (u, v, 0) px with Label ("" when unmatched),
        Matched, Confidence, Residual (px, under the verifying DLT), ContrastToNoise, Roundness,
        Diameter, Response and FramePosition; the input's field data plus DetectionProjectionMatrix
        (3x4 row-major), DetectionRMSResidual, DetectionMatched, DetectionMirrored, MissingPellets.
        Outputs 1 (Pellets, pixels) and 2 (Model Pellets, frame mm) hold the matched pellets only,
        one label each: the Markers and Input of Angiogram Camera.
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
        <Documentation>
          An angiogram (2D vtkImageData in pixel coordinates: point (u, v, 0) is column u, row v of
          the stored image), unsubtracted so that the pellets show.
        </Documentation>
      </InputProperty>
      <StringVectorProperty name="SelectInputScalars" label="Intensity" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2" animateable="0">
        <ArrayListDomain name="array_list" attribute_type="Scalars" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input" />
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>
          The point array to search: the unsubtracted angiogram (the Stereotactic Phantom's
          "Unsubtracted", its active scalars).
        </Documentation>
      </StringVectorProperty>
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
          The frame imaged: Automatic takes the model in the angiogram's field data "FrameModel"
          (the Stereotactic Phantom writes it), a model shipped with the plugin by name, or File.
          The model must list pellets for the view.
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
      <StringVectorProperty name="View" label="View" command="SetView" number_of_elements="1"
                            default_values="Automatic">
        <StringListDomain name="list">
          <String value="Automatic" />
          <String value="PA" />
          <String value="LAT" />
        </StringListDomain>
        <Documentation>
          Whose pellets to find: Automatic reads the angiogram's field data "ViewDirection"; PA or
          LAT (or another view the model names) picks the model's pellets for that view.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Polarity" label="Polarity" command="SetPolarity"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Automatic" />
          <Entry value="1" text="Bright" />
          <Entry value="2" text="Dark" />
        </EnumerationDomain>
        <Documentation>
          Bright: the pellets are brighter than their surroundings (line integrals or log images,
          as the phantom's "Unsubtracted"). Dark: raw X-ray intensity. Automatic takes the polarity
          whose strongest blobs respond more, and the other one if its blobs cannot be labelled.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PixelSpacing" label="Pixel Spacing" command="SetPixelSpacing"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Detector pixel spacing in mm; 0 reads the field data "ImagerPixelSpacing" (the phantom and
          the angiogram reader write it), else "PixelSpacing".
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MagnificationRange" label="Magnification Range"
                            command="SetMagnificationRange" number_of_elements="2" default_values="1.0 2.0">
        <Documentation>
          Smallest and largest magnification of the plates (source-to-detector over source-to-pellet
          distance): with the pixel spacing it sets the pellets' expected image size and bounds the
          plates' size in the image.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PelletDiameterRange" label="Pellet Diameter Range"
                            command="SetPelletDiameterRange" number_of_elements="2" default_values="0 0"
                            panel_visibility="advanced">
        <Documentation>
          Expected pellet image diameters in pixels, replacing the ones derived from the model, the
          pixel spacing and the magnification range; 0 0 derives them.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumContrastToNoise" label="Minimum Contrast To Noise"
                            command="SetMinimumContrastToNoise" number_of_elements="1" default_values="5"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="100" />
        <Documentation>
          Blobs whose peak above the fitted background is below this many noise standard deviations
          (the image noise or the background's misfit, whichever is larger) are dropped.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MatchTolerance" label="Match Tolerance" command="SetMatchTolerance"
                            number_of_elements="1" default_values="2">
        <DoubleRangeDomain name="range" min="0.1" max="20" />
        <Documentation>
          A pellet is matched when its projection under the verifying DLT lies within this many
          pixels of a blob.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumCandidates" label="Maximum Candidates"
                         command="SetMaximumCandidates" number_of_elements="1" default_values="16"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="6" max="40" />
        <Documentation>
          The strongest blobs tried as pellets of the labelling hypotheses (the time grows with its
          fourth power); every blob is matched against the verified projection.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OrientationPrior" label="Orientation Prior" command="SetOrientationPrior"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="View Convention" />
          <Entry value="1" text="Input Projection Matrix" />
          <Entry value="2" text="None" />
        </EnumerationDomain>
        <Documentation>
          What chooses among labellings that fit equally well (a symmetric frame): the view
          convention (the image seen from the source with the head up: PA with the source
          posterior, LAT with the source at the patient's right), the camera of the angiogram's
          field data "ProjectionMatrix" (a nominal projection), or none (the smallest residual).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="MirroredImage" label="Mirrored Image" command="SetMirroredImage"
                         number_of_elements="1" default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          The image is stored mirrored left-right (seen from the detector side): the view
          convention is mirrored too, so a symmetric frame is labelled the right way round.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="OrientationPrior" value="0" />
        </Hints>
      </IntVectorProperty>
      <StringVectorProperty name="DetectionInfo" label="Detection" command="GetDetectionInfo"
                            information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper />
        <Documentation>
          The last detection: model and view, pellets matched among the blobs, the DLT residual
          (px), whether the image is mirrored, the labellings that fit equally, pellets not found.
        </Documentation>
      </StringVectorProperty>
      <OutputPort name="Fiducials" index="0" />
      <OutputPort name="Pellets" index="1" />
      <OutputPort name="Model Pellets" index="2" />
      <Hints>
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="StereoTriangulation" class="vtkAFStereoTriangulation"
                 label="Stereo Triangulation">
      <Documentation
        short_help="3D points in frame mm from labelled pixels in two or more calibrated angiograms, with their depth uncertainty."
        long_help="Triangulates labelled 2D points of two or more views by least-squares reprojection, with residuals and covariance.">
        Each input is the 2D points (u, v, 0) in pixels of one angiogram, with a "Label" string
        point array that matches them across views and the view's camera as field data
        ProjectionMatrix (12 values, 3x4 row-major, frame mm to pixels), as the Stereotactic
        Phantom's angiograms carry it, or from the Cameras input (one Angiogram Camera per view, in
        the same order). Every label seen in two or more views becomes one 3D point
        (frame mm) minimising the sum of squared reprojection errors (a normalised linear DLT
        refined by Levenberg-Marquardt), with ReprojectionRMS and per-view Residuals (px, NaN where
        a view lacks the label), Covariance (9 values, mm^2) = Pixel Noise^2 (J^T J)^-1,
        DepthUncertainty (1 sigma along the mean viewing direction, mm), LateralUncertainty (1 sigma
        across it, mm), StereoAngle (the widest angle between the rays, degrees) and ViewCount. The
        depth uncertainty grows as 1 / sin(half the stereo angle): a 3 degree pair is about 7/3
        times less certain in depth than a 7 degree one. Output 1 is a table with the same per row.
        Labels seen in one view, or whose rays are nearly parallel or meet behind a source, are
        left out with a warning naming them. Fewer than two views, a missing or singular
        ProjectionMatrix, a missing Label array, a non-finite pixel, a duplicated label or no label
        shared by two views is an error with empty outputs.
      </Documentation>
      <InputProperty name="Input" command="AddInputConnection" clean_command="RemoveAllViews"
                     multiple_input="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>
          Two or more views: per view the labelled pixels (u, v, 0) with field data
          ProjectionMatrix (and optionally ViewName).
        </Documentation>
      </InputProperty>
      <InputProperty name="Cameras" label="Cameras" command="AddInputConnection"
                     clean_command="RemoveAllCameras" port_index="1" multiple_input="1">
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
          Optional: one camera per view, in the order of the views (each view's Angiogram Camera),
          replacing the points' own ProjectionMatrix.
        </Documentation>
      </InputProperty>
      <DoubleVectorProperty name="PixelNoise" label="Pixel Noise" command="SetPixelNoise"
                            number_of_elements="1" default_values="0.3">
        <DoubleRangeDomain name="range" min="0.001" max="10" />
        <Documentation>
          Standard deviation of a picked pixel position per image axis, in pixels (default 0.3):
          scales the covariance and the depth and lateral uncertainties.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MinimumStereoAngle" label="Minimum Stereo Angle"
                            command="SetMinimumStereoAngle" number_of_elements="1"
                            default_values="0.5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="30" />
        <Documentation>
          Rays closer to parallel than this many degrees (default 0.5) do not determine a depth;
          such labels are left out.
        </Documentation>
      </DoubleVectorProperty>
      <OutputPort name="Points" index="0" />
      <OutputPort name="Table" index="1" />
      <Hints>
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>

    <SourceProxy name="AngiogramCamera" class="vtkAFAngiogramCamera" label="Angiogram Camera">
      <Documentation
        short_help="Recovers an angiogram's 3x4 perspective projection from frame markers."
        long_help="Fits the projection of an angiogram to markers with known frame positions, matched by label.">
        The normalised direct linear transform starts a Levenberg-Marquardt fit of the
        reprojection error (the maximum-likelihood camera under isotropic pixel noise) with only the
        degrees of freedom of the chosen camera model: Projective (11), Pinhole (9: square pixels,
        no skew) or Known Intrinsics (6: the pose; focal length from the source-to-detector distance
        and the pixel spacing). Automatic keeps Pinhole (or Known Intrinsics, when the angiogram's
        metadata give them) unless a likelihood-ratio test proves a larger model at a false-alarm
        rate of 0.001 (0.0001 to overrule the metadata), and says why (ModelReason). Outputs: a table with the projection matrix (12 values, row-major, normalised), the
        decomposition P = K [R | t] (focal length, piercing point, source position, rotation,
        aspect, skew), the residuals, the covariance of the source and piercing point from the
        Jacobian, the condition number, and a ParaView view camera (position, focal point, view up,
        view angle, window centre); the source, frustum and marker rays as polydata for the 3D
        view; and every marker's residual.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>The markers' 3D positions in frame millimetres, with a "Label" string array.</Documentation>
      </InputProperty>
      <InputProperty name="Markers" label="Markers" command="SetInputConnection" port_index="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet" />
        </DataTypeDomain>
        <Documentation>The markers in the angiogram: points (u, v, 0) in pixels, labelled like the 3D ones.</Documentation>
      </InputProperty>
      <InputProperty name="Angiogram" label="Angiogram" command="SetInputConnection" port_index="2">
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
          Optional: the angiogram, for its size and metadata (ImagerPixelSpacing or PixelSpacing,
          SourceToDetectorDistance, PiercingPoint), which Known Intrinsics and the mm outputs use.
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="CameraModel" label="Camera Model" command="SetCameraModel"
                         number_of_elements="1" default_values="3">
        <EnumerationDomain name="enum">
          <Entry value="3" text="Automatic" />
          <Entry value="0" text="Projective" />
          <Entry value="1" text="Pinhole" />
          <Entry value="2" text="Known Intrinsics" />
        </EnumerationDomain>
        <Documentation>
          Projective: 11 degrees of freedom (focal lengths, skew, piercing point, pose). Pinhole: 9
          (square pixels, zero skew). Known Intrinsics: 6 (the pose only). Automatic: the least model
          that no larger one beats: each larger model's drop of the squared residual, over sigma^2,
          is tested against chi-square (PixelNoise given) or F (sigma from the Projective fit's
          residual) at a false-alarm rate of 0.001 (0.0001 against Known Intrinsics, which are used
          when the metadata give them); X-ray detectors have square pixels and no skew, so Pinhole
          is kept unless the markers prove skew or unequal pixel sizes.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Robust" label="Robust" command="SetRobust" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>Find mislabelled markers by consensus of 6-marker samples (RANSAC) before the refinement.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="InlierThreshold" label="Inlier Threshold" command="SetInlierThreshold"
                            number_of_elements="1" default_values="3">
        <DoubleRangeDomain name="range" min="0.01" />
        <Documentation>Largest reprojection error in pixels of a marker that agrees with a robust sample.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Robust" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PixelNoise" label="Pixel Noise" command="SetPixelNoise"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Marker localisation noise in pixels (1 sigma) for the model choice and the covariances; 0
          estimates it from the residuals.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FocalLength" label="Focal Length" command="SetFocalLength"
                            number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Known focal length in pixels; 0 takes source-to-detector distance / pixel spacing from the angiogram.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UsePiercingPoint" label="Use Piercing Point" command="SetUsePiercingPoint"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>Known Intrinsics with the Piercing Point below, instead of the angiogram's PiercingPoint or its centre.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="PiercingPoint" label="Piercing Point" command="SetPiercingPoint"
                            number_of_elements="2" default_values="0 0" panel_visibility="advanced">
        <Documentation>Known piercing point (u0, v0) in pixels, when Use Piercing Point is on.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="UsePiercingPoint" value="1" />
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="PixelSpacing" label="Pixel Spacing" command="SetPixelSpacing"
                            number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>Detector pixel spacing in mm for the focal distance in mm; 0 takes it from the angiogram.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ImageSize" label="Image Size" command="SetImageSize"
                         number_of_elements="2" default_values="0 0">
        <IntRangeDomain name="range" min="0 0" />
        <Documentation>
          Width and height of the angiogram in pixels, for the view camera (view angle and window
          centre), the frustum and the image centre; 0 0 takes the size of the angiogram on the
          Angiogram input. Set it when no angiogram is connected.
        </Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="CameraInfo" label="Camera" command="GetCameraInfo"
                            information_only="1" number_of_elements="1" default_values="">
        <SimpleStringInformationHelper />
        <Documentation>The last fit: model and why, residual, source and piercing point with their uncertainty, warnings.</Documentation>
      </StringVectorProperty>
      <OutputPort name="Camera" index="0" />
      <OutputPort name="Geometry" index="1" />
      <OutputPort name="Residuals" index="2" />
      <Hints>
        <ShowInMenu category="Stereotaxy" show_in_toolbar="1" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
