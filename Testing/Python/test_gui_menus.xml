<?xml version="1.0" ?>
<!-- The stereotaxy workflow built the way a user builds it in the ParaView GUI, played by ParaView's
     own test player (paraview -test-script=this file; GUI.MenusBuildTheWorkflow in
     Testing/Python/CMakeLists.txt): every source and filter comes from the Sources > Stereotaxy and
     Filters > Stereotaxy menus (the Stereotaxy toolbar is checked to be shown), its settings are typed into the
     Properties panel, Apply is the panel's button, the inputs of a filter with several are chosen
     in ParaView's input dialog, and the Python trace is started and stopped from the Tools menu and
     saved from its editor. The last event runs test_gui_menus.py in the GUI's Python shell, which
     saves the state, the views and the outputs and compares them with pvbatch's replays. -->
<pqevents>
  <!-- The trace, with ParaView's default options. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuTools" />
  <pqevent object="pqClientMainWindow/menubar/menuTools" command="activate" arguments="actionToolsStartStopTrace" />
  <pqevent object="TraceOptionsDialog/widget/OKButton" command="activate" arguments="" />

  <!-- Sources > Stereotaxy > Stereotactic Phantom: a CT with a 10-degree gantry tilt, 40 slices of
       3 mm, angiograms sampled once per pixel (DetectorSubsamples 1). -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuSources" />
  <pqevent object="pqClientMainWindow/menubar/menuSources/Stereotaxy" command="activate" arguments="StereotacticPhantom" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/NumberOfSlices/IntRangeWidget/LineEdit" command="set_string" arguments="40" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/SliceSpacing/DoubleLineEdit0" command="set_string" arguments="3" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/SliceThickness/DoubleLineEdit0" command="set_string" arguments="3" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/GantryTilt/DoubleRangeWidget/DoubleLineEdit" command="set_string" arguments="10" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/DetectorSubsamples/IntRangeWidget/LineEdit" command="set_string" arguments="1" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- The Stereotaxy toolbar is shown. -->
  <pqcheck object="pqClientMainWindow/Stereotaxy" property="visible" arguments="true" />

  <!-- The CT (the phantom's first port): Gantry Tilt Correction, then Frame Localization. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/0:0" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/0:0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="GantryTiltCorrection" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="FrameLocalization" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- The left PA angiogram (the phantom's second port): its pellets. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="AngiogramFiducialDetection" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Angiogram Camera: the model pellets (the detection's third port) as its input, the pellets
       found (second port) as Markers and the angiogram as Angiogram, chosen in the input dialog. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/1:0/0:0/2:0" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/1:0/0:0/2:0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="AngiogramCamera" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonFrame/Markers" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/1:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/1:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonFrame/Angiogram" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonBox/1QPushButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Perspective Pyramid: the CT in frame mm (Frame Localization) and the camera (now the
       server's second item: a filter with several inputs is listed at the top level). -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/0:0/0:0/0:0" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/0:0/0:0/0:0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="PerspectivePyramid" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonFrame/Camera" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mousePress" arguments="1,1,0,40,8,/0:0/1:0/0:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mouseRelease" arguments="1,0,0,40,8,/0:0/1:0/0:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonBox/1QPushButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/PropertiesFrame/ProxyPanel/SliceSpacing/DoubleLineEdit0" command="set_string" arguments="2" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Over Projection of the pyramid (active after Apply). -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="OverProjection" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Angiogram Fusion: the angiogram, with the rendering over it. -->
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mousePress" arguments="1,1,0,40,8,/0:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/pipelineBrowserDock/pipelineBrowser" command="mouseRelease" arguments="1,0,0,40,8,/0:0/0:0/1:0" />
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuFilters" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Stereotaxy" command="activate" arguments="AngiogramFusion" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonFrame/Rendering" command="set_boolean" arguments="true" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mousePress" arguments="1,1,0,40,8,/0:0/2:0/0:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/pipelineView" command="mouseRelease" arguments="1,0,0,40,8,/0:0/2:0/0:0" />
  <pqevent object="pqClientMainWindow/SelectInputDialog/buttonBox/1QPushButton0" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />

  <!-- Let the GUI draw what Apply showed (a new view's camera is reset at its first draw). -->
  <pqevent object="pqClientMainWindow" command="process_events" arguments="2000" />

  <!-- Stop the trace; save it from ParaView's script editor. -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menuTools" />
  <pqevent object="pqClientMainWindow/menubar/menuTools" command="activate" arguments="actionToolsStartStopTrace" />
  <pqevent object="pqClientMainWindow/0pqPythonScriptEditor0/PythonScriptEditorMenuBar/File" command="activate" arguments="Save &amp;As..." />
  <pqevent object="pqClientMainWindow/0pqPythonScriptEditor0/FileOpenDialog" command="filesSelected" arguments="$PARAVIEW_TEST_ROOT/gui_trace.py" />

  <pqevent object="pqClientMainWindow" command="process_events" arguments="1000" />

  <!-- Compare with pvbatch (test_gui_menus.py, in the GUI's own Python shell). -->
  <pqevent object="pqClientMainWindow/menubar" command="activate" arguments="menu_View" />
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/consoleWidget" command="executeCommand" arguments="import os; exec(open(os.path.join(os.environ['AF_SOURCE'], 'Testing', 'Python', 'test_gui_menus.py')).read())" />
</pqevents>
