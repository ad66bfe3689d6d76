<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="DICOMArchive"
                 class="vtkAFDICOMArchive"
                 label="DICOM Archive">
      <Documentation
        short_help="Finds CT, MR and angiogram series on a DICOM archive (PACS), retrieves one into a local cache and reads it."
        long_help="Queries a DICOM server by C-FIND (DIMSE) or QIDO-RS (DICOMweb), retrieves the chosen series once by C-GET or WADO-RS into a cache folder, and reads it with the Medical Volume Reader (CT, MR) or the Angiogram Reader (XA, RF, CR, DX).">
        Talks to a DICOM archive. DIMSE: C-ECHO, C-FIND at patient, study and series level and
        C-GET, with the server's Host, Port and AE title (Called AE Title) and ours (Calling AE
        Title, which the server must list among its known modalities). C-GET brings the images
        back over our own association, so no storage SCP, listening port or firewall opening is
        needed on this machine (C-MOVE would need all three). DICOMweb: QIDO-RS search and WADO-RS
        retrieval under DICOMweb URL. The matching keys are Patient ID, Patient Name and
        Accession Number (* and ? wildcards), a study date range, Modality and Study Instance
        UID; empty keys match everything. After the search the Series Instance UID list holds
        every matching series (modality, number, description, images, patient, date). The chosen
        series is retrieved once into Cache Folder/STUDY/SERIES: the images arrive in a staging
        folder, each is checked to belong to the series, the reader of its modality then reads
        the whole series, and only then is it moved into place with a completion marker, so an
        interrupted, refused or unreadable retrieval leaves nothing a later read would take for
        complete. The output is what the Medical Volume Reader (CT, MR: true geometry, gantry
        tilt kept) or the Angiogram Reader (XA, RF, CR, DX) gives for the cached files. Errors
        say what to fix: an unreachable server (Host, Port), a rejected association (AE titles),
        a query that matches nothing, a series that fails the reader's checks.
      </Documentation>

      <IntVectorProperty name="Transport" label="Transport" command="SetTransport"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="DIMSE" />
          <Entry value="1" text="DICOMweb" />
        </EnumerationDomain>
        <Documentation>
          How to talk to the archive. DIMSE (default): DICOM's own protocol, C-ECHO, C-FIND and
          C-GET to Host and Port. DICOMweb: QIDO-RS and WADO-RS over HTTP under DICOMweb URL.
        </Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="Host" label="Host" command="SetHost" number_of_elements="1"
                            default_values="">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Transport" value="0" />
        </Hints>
        <Documentation>
          The DICOM server's host name or IP address (DIMSE). Empty (default): nothing is asked
          until it is set.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="DICOMPort" label="DICOM Port" command="SetPort" number_of_elements="1"
                         default_values="4242">
        <IntRangeDomain name="range" min="1" max="65535" />
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Transport" value="0" />
        </Hints>
        <Documentation>
          The DICOM server's TCP port (DIMSE), often 104 or 4242 (default). (Python name
          DICOMPort: a proxy's own Port attribute is its output port.)
        </Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="CalledAETitle" label="Called AE Title" command="SetCalledAETitle"
                            number_of_elements="1" default_values="ORTHANC">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Transport" value="0" />
        </Hints>
        <Documentation>
          The server's application entity title, 1 to 16 characters (DIMSE). Default ORTHANC. A
          server that checks it rejects the association when it is wrong.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CallingAETitle" label="Calling AE Title"
                            command="SetCallingAETitle" number_of_elements="1"
                            default_values="ANGIOFUSION">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Transport" value="0" />
        </Hints>
        <Documentation>
          Our application entity title, 1 to 16 characters (DIMSE). Default ANGIOFUSION. The
          server must know it (in Orthanc: DicomModalities) to let us query and retrieve.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="DICOMwebURL" label="DICOMweb URL" command="SetDICOMwebURL"
                            number_of_elements="1" default_values="">
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="Transport" value="1" />
        </Hints>
        <Documentation>
          The server's DICOMweb root (DICOMweb), http:// or https://, for Orthanc's DICOMweb
          plugin http://HOST:8042/dicom-web. Empty (default): nothing is asked until it is set.
          No credentials are sent.
        </Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="Timeout" label="Timeout" command="SetTimeout"
                            number_of_elements="1" default_values="30" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.1" max="3600" />
        <Documentation>
          Seconds to wait for the server to connect or answer, and the longest silence allowed
          while a series arrives (a long transfer that keeps moving is not cut). Default 30.
        </Documentation>
      </DoubleVectorProperty>

      <StringVectorProperty name="CacheFolder" label="Cache Folder" command="SetCacheFolder"
                            number_of_elements="1" default_values="">
        <FileListDomain name="files" />
        <Hints>
          <UseDirectoryName />
        </Hints>
        <Documentation>
          The folder retrieved series are kept in, one folder per study and series; a series is
          retrieved once and read from here afterwards. Empty (default): the user's cache,
          $XDG_CACHE_HOME (or ~/.cache)/AngioFusion/archive.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="PatientID" label="Patient ID" command="SetPatientID"
                            number_of_elements="1" default_values="">
        <Documentation>Matching key PatientID (0010,0020); * and ? are wildcards; empty matches all.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="PatientName" label="Patient Name" command="SetPatientName"
                            number_of_elements="1" default_values="">
        <Documentation>
          Matching key PatientName (0010,0010) in DICOM form FAMILY^GIVEN; * and ? are wildcards
          (DOE^J*); empty matches all.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="StudyDateFrom" label="Study Date From" command="SetStudyDateFrom"
                            number_of_elements="1" default_values="">
        <Documentation>
          First study date of the range, YYYYMMDD or YYYY-MM-DD; empty: no lower bound.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="StudyDateTo" label="Study Date To" command="SetStudyDateTo"
                            number_of_elements="1" default_values="">
        <Documentation>
          Last study date of the range (inclusive), YYYYMMDD or YYYY-MM-DD; empty: no upper bound.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="AccessionNumber" label="Accession Number"
                            command="SetAccessionNumber" number_of_elements="1" default_values="">
        <Documentation>Matching key AccessionNumber (0008,0050); * and ? are wildcards; empty matches all.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="Modality" label="Modality" command="SetModality"
                            number_of_elements="1" default_values="">
        <Documentation>
          Only series of this modality (CT, MR, XA, RF...), one value without wildcards; empty:
          every modality.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="StudyInstanceUID" label="Study Instance UID"
                            command="SetStudyInstanceUID" number_of_elements="1" default_values=""
                            panel_visibility="advanced">
        <Documentation>Only the series of this study (a UID from the Studies list); empty: every matching study.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesUIDList" command="GetSeriesUIDList" information_only="1"
                            number_of_elements_per_command="1" repeat_command="1">
        <StringArrayHelper />
        <Documentation>"None", then the Series Instance UID of every matching series.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesChoices" command="GetSeriesChoiceList"
                            information_only="1" number_of_elements_per_command="1"
                            repeat_command="1">
        <StringArrayHelper />
        <Documentation>
          The series list the GUI shows: "None (query only)", then one line per matching series,
          its UID first, then modality, series number, description, images, patient and study date.
        </Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesDescriptions" label="Series Descriptions"
                            command="GetSeriesDescriptionList" information_only="1"
                            number_of_elements_per_command="1" repeat_command="1">
        <StringArrayHelper />
        <Documentation>One line per entry of SeriesUIDList: modality, number, description, images, patient, date.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="Studies" label="Studies" command="GetStudyList"
                            information_only="1" number_of_elements_per_command="1"
                            repeat_command="1">
        <StringArrayHelper />
        <Documentation>The matching studies: Study Instance UID, date, description, patient, accession number.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="Patients" label="Patients" command="GetPatientList"
                            information_only="1" number_of_elements_per_command="1"
                            repeat_command="1">
        <StringArrayHelper />
        <Documentation>The matching patients (patient-level C-FIND; for DICOMweb, those of the matching studies).</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="SeriesInstanceUID" label="Series Instance UID"
                            command="SetSeriesInstanceUID" number_of_elements="1"
                            default_values="None">
        <StringListDomain name="list">
          <RequiredProperties>
            <Property name="SeriesChoices" function="StringInfo" />
          </RequiredProperties>
        </StringListDomain>
        <Documentation>
          The series to retrieve and read: a UID from the list (a list line selects by the UID
          it starts with). None (default): search only, the output stays empty.
        </Documentation>
      </StringVectorProperty>

      <IntVectorProperty name="Frame" label="Frame" command="SetFrame" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <Documentation>The frame of an angiogram (XA, RF) series to read, 0-based. Default 0.</Documentation>
      </IntVectorProperty>

      <IntVectorProperty name="Refresh" label="Refresh" command="SetRefresh"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <Documentation>
          The server is asked again only when a key or the server changes; change this number to
          search again with the same keys (after new studies arrived).
        </Documentation>
      </IntVectorProperty>

      <StringVectorProperty name="ServerStatus" label="Server Status" command="GetServerStatus"
                            information_only="1">
        <SimpleStringInformationHelper />
        <Documentation>The server's answer to C-ECHO (or to a QIDO-RS request), with its time.</Documentation>
      </StringVectorProperty>

      <StringVectorProperty name="CachedSeriesFolder" label="Cached Series Folder"
                            command="GetCachedSeriesFolder" information_only="1">
        <SimpleStringInformationHelper />
        <Documentation>The cache folder of the series read; the same files open in the readers directly.</Documentation>
      </StringVectorProperty>

      <DoubleVectorProperty name="RetrievalSeconds" label="Retrieval Seconds"
                            command="GetRetrievalSeconds" information_only="1"
                            number_of_elements="1" default_values="0">
        <SimpleDoubleInformationHelper />
        <Documentation>Wall time of the last retrieval in seconds; 0 when the series came from the cache.</Documentation>
      </DoubleVectorProperty>

      <IntVectorProperty name="RetrievedInstances" label="Retrieved Instances"
                         command="GetRetrievedInstances" information_only="1"
                         number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper />
        <Documentation>Instances the last retrieval received; 0 when the series came from the cache.</Documentation>
      </IntVectorProperty>

      <DoubleVectorProperty name="RetrievedBytes" label="Retrieved Bytes"
                            command="GetRetrievedBytes" information_only="1"
                            number_of_elements="1" default_values="0">
        <SimpleDoubleInformationHelper />
        <Documentation>Bytes the last retrieval received (stored instances for DIMSE, the HTTP body for DICOMweb).</Documentation>
      </DoubleVectorProperty>

      <Hints>
        <!-- A volume (or points) in mm: a 3D view, never over an image in pixels. -->
        <View type="RenderView" port="0" />
        <ShowInMenu category="Stereotaxy" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
