# pvpython / pvbatch tests. Each script gets the plugin's path; rendering tests run under Xvfb
# (Debian's ParaView renders through GLX only).
find_program(PVPYTHON_EXECUTABLE pvpython REQUIRED)
find_program(PVBATCH_EXECUTABLE pvbatch REQUIRED)
find_program(XVFB_EXECUTABLE Xvfb REQUIRED)
set(plugin_file "$<TARGET_FILE:AngioFusion>")
# Each rendering test gets its own X server, which picks a display no other server holds.
set(with_xvfb "${PROJECT_SOURCE_DIR}/scripts/with-xvfb")

# A slower build (the sanitizers' -O1 with their checks: scripts/sanitize.sh sets 8) runs the same
# tests with every time limit multiplied.
set(ANGIOFUSION_TEST_TIMEOUT_FACTOR 1 CACHE STRING
  "Multiplies the time limit of every pvpython, MPI and GUI test (a sanitizer build runs slower)")
function (angiofusion_timeout variable seconds)
  math(EXPR scaled "${seconds} * ${ANGIOFUSION_TEST_TIMEOUT_FACTOR}")
  set(${variable} "${scaled}" PARENT_SCOPE)
endfunction ()

function (angiofusion_python_test name script)
  cmake_parse_arguments(arg "RENDERING" "TIMEOUT" "" ${ARGN})
  set(command "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/${script}" --plugin "${plugin_file}")
  if (arg_RENDERING)
    set(command "${with_xvfb}" ${command} --output "${CMAKE_CURRENT_BINARY_DIR}/${name}")
  endif ()
  add_test(NAME "${name}" COMMAND ${command})
  if (NOT arg_TIMEOUT)
    set(arg_TIMEOUT 300)
  endif ()
  angiofusion_timeout(arg_TIMEOUT ${arg_TIMEOUT})
  set_tests_properties("${name}" PROPERTIES TIMEOUT "${arg_TIMEOUT}" LABELS "pvpython")
endfunction ()

angiofusion_python_test(Python.PluginLoads test_plugin_load.py)
angiofusion_python_test(Python.PhantomGeometry test_phantom_geometry.py)
angiofusion_python_test(Python.PhantomBadInput test_phantom_bad_input.py)
angiofusion_python_test(Python.MedicalVolumeReader test_medical_volume_reader.py)
angiofusion_python_test(Python.AngiogramReader test_angiogram_reader.py)
angiofusion_python_test(Python.FiducialReader test_fiducial_reader.py)
angiofusion_python_test(Python.HostileFiles test_hostile_files.py)
angiofusion_python_test(Python.NonFiniteVoxelsThroughEveryFilterAndMode test_non_finite_voxels.py RENDERING)
angiofusion_python_test(Python.FileOpenPicksTheReaderEachFileTypeNeeds test_readers_by_file_type.py)
angiofusion_python_test(Python.StatesKeepTheReadersAndTheirViewsAcrossVersions test_reader_state_round_trip.py RENDERING)
angiofusion_python_test(Python.TracesOfTheFileOpenReadersReplayIdentically test_reader_trace_round_trip.py RENDERING)
angiofusion_python_test(Python.RealVolumes test_real_volumes.py)
angiofusion_python_test(Python.GantryTiltCorrection test_gantry_tilt_correction.py)
angiofusion_python_test(Python.IsotropicResample test_isotropic_resample.py)
angiofusion_python_test(Python.LandmarkRegistration test_landmark_registration.py)
angiofusion_python_test(Python.TransformResample test_transform_resample.py)
angiofusion_python_test(Python.PerspectivePyramid test_perspective_pyramid.py)
angiofusion_python_test(Python.PyramidPipelineInformation test_pipeline_information.py)
angiofusion_python_test(Python.OverProjection test_over_projection.py)
angiofusion_python_test(Python.BenchmarkVolumeReferenceHasClosedFormAnswers test_volume_reference.py)
angiofusion_python_test(Python.RenderingPSF test_rendering_psf.py)
angiofusion_python_test(Python.Trajectory test_trajectory.py)
angiofusion_python_test(Python.CineLoop test_cine_loop.py)
angiofusion_python_test(Python.AngiogramFusion test_angiogram_fusion.py)
angiofusion_python_test(Python.FrameLocalization test_frame_localization.py)
angiofusion_python_test(Python.FrameLocalizationInputs test_frame_localization_inputs.py)
angiofusion_python_test(Python.AngiogramFiducialDetection test_angiogram_fiducial_detection.py)
angiofusion_python_test(Python.AngiogramCamera test_angiogram_camera.py)
angiofusion_python_test(Python.AngiogramViewCamera test_angiogram_view_camera.py RENDERING)
angiofusion_python_test(Python.OverCompositeRepresentation test_over_composite_representation.py RENDERING)
angiofusion_python_test(Python.OverCompositeNeverDrawsAnOpaqueSquareOrAnError test_over_composite_first_view.py RENDERING)
angiofusion_python_test(Python.ApplyShowsVolumesAsVolumesAndEachAngiogramInItsOwnView test_display_after_apply.py RENDERING)
angiofusion_python_test(Python.StereotaxyWorkflowRegistersEachAngiogramWithItsRendering test_stereotaxy_workflow.py RENDERING)
angiofusion_python_test(Python.AngiogramPipeline test_angiogram_pipeline.py)
angiofusion_python_test(Python.StereoTriangulation test_stereo_triangulation.py)
angiofusion_python_test(Python.PhantomRendering test_phantom_rendering.py RENDERING)
# The DICOM Archive against a real Orthanc that each test starts on free ports and stops.
find_program(ORTHANC_EXECUTABLE Orthanc PATHS /usr/sbin)
angiofusion_python_test(Python.DICOMArchiveBadInput test_dicom_archive_bad_input.py TIMEOUT 120)
if (ORTHANC_EXECUTABLE)
  foreach (transport IN ITEMS DIMSE DICOMweb)
    add_test(NAME "Python.DICOMArchive${transport}"
      COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_dicom_archive.py"
        --plugin "${plugin_file}" --transport "${transport}")
    angiofusion_timeout(archive_timeout 180)
    set_tests_properties("Python.DICOMArchive${transport}" PROPERTIES TIMEOUT ${archive_timeout} LABELS "pvpython;network")
  endforeach ()
else ()
  message(WARNING "Orthanc not found: the DICOM Archive tests against a server are not built; "
                  "scripts/install-deps.sh installs orthanc and orthanc-dicomweb")
endif ()
# The same pipeline on 1 and 2 MPI ranks of pvbatch (mpiexec from openmpi-bin): outputs and
# screenshots identical, the second rank holding nothing. The factor reaches the scripts too: they
# bound the processes they start.
find_program(MPIEXEC_PROGRAM mpiexec)
if (MPIEXEC_PROGRAM)
  # test_mpi_ranks.py as test `name`, its results in the build tree's `folder`, and its options.
  angiofusion_timeout(mpi_timeout 600)
  function (angiofusion_mpi_test name folder)
    add_test(NAME ${name}
      COMMAND "${with_xvfb}" "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_mpi_ranks.py"
        --plugin "${plugin_file}" --output "${CMAKE_CURRENT_BINARY_DIR}/${folder}"
        --mri "${PROJECT_SOURCE_DIR}/data/mricron/usr/share/mricron/templates/ch2.nii.gz" ${ARGN})
    set_tests_properties(${name} PROPERTIES TIMEOUT ${mpi_timeout} LABELS "pvpython;mpi"
      ENVIRONMENT "ANGIOFUSION_TEST_TIMEOUT_FACTOR=${ANGIOFUSION_TEST_TIMEOUT_FACTOR}")
  endfunction ()
  angiofusion_mpi_test(Python.MPIRanksGiveTheSameResults Python.MPIRanks)
  # The same pipeline through a pvpython client of a pvserver on 127.0.0.1 that loaded the plugin
  # at start-up (the test starts it on a free port and it exits with its client).
  angiofusion_mpi_test(Python.ClientServerGivesTheSameResults Python.ClientServer --client-server)
  # The same through a pvserver on 2 MPI ranks that renders every image: both ranks march each
  # "Over Composite" view, each a depth segment of every ray (their timer logs say so).
  angiofusion_mpi_test(Python.ParallelServerSharesTheViews Python.ParallelServer --client-server
    --server-ranks 2)
else ()
  message(WARNING "mpiexec not found: the MPI test is not built; scripts/install-deps.sh installs openmpi-bin")
endif ()
# Every example of every page in one process: 80 s here, 50 to 60 times that under the sanitizers.
angiofusion_python_test(Python.DocumentationExamples test_documentation_examples.py RENDERING TIMEOUT 600)

# Loading through PV_PLUGIN_PATH, as a user who sets it once would.
add_test(NAME Python.PluginLoadsFromSearchPath
  COMMAND "${PVPYTHON_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/test_plugin_search_path.py")
angiofusion_timeout(search_path_timeout 120)
set_tests_properties(Python.PluginLoadsFromSearchPath PROPERTIES
  ENVIRONMENT "PV_PLUGIN_PATH=$<TARGET_FILE_DIR:AngioFusion>" TIMEOUT ${search_path_timeout} LABELS "pvpython")

# The ParaView GUI loads the plugin by name from its search path (as Tools > Manage Plugins does)
# and shows the phantom; --dr keeps the user's settings (and their plugin list) out of it.
find_program(PARAVIEW_GUI_EXECUTABLE paraview REQUIRED)
add_test(NAME GUI.PluginLoadsInParaView
  COMMAND "${with_xvfb}" "${PARAVIEW_GUI_EXECUTABLE}" --dr
    "--plugin-search-paths=$<TARGET_FILE_DIR:AngioFusion>" --plugins=AngioFusion
    "--script=${CMAKE_CURRENT_SOURCE_DIR}/test_gui_plugin_load.py")
angiofusion_timeout(gui_load_timeout 180)
set_tests_properties(GUI.PluginLoadsInParaView PROPERTIES TIMEOUT ${gui_load_timeout} LABELS "gui")

# The workflow built in the GUI (its own proxies, Apply's way of showing) against pvbatch's images
# of the same script.
add_test(NAME GUI.WorkflowInParaViewMatchesPvbatch
  COMMAND "${with_xvfb}" "${PARAVIEW_GUI_EXECUTABLE}" --dr
    "--plugin-search-paths=$<TARGET_FILE_DIR:AngioFusion>" --plugins=AngioFusion
    "--script=${CMAKE_CURRENT_SOURCE_DIR}/test_gui_workflow.py")
angiofusion_timeout(gui_workflow_timeout 400)
set_tests_properties(GUI.WorkflowInParaViewMatchesPvbatch PROPERTIES
  ENVIRONMENT "AF_PLUGIN=$<TARGET_FILE:AngioFusion>;AF_SOURCE=${PROJECT_SOURCE_DIR};AF_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/GUI.Workflow;AF_PVBATCH=${PVBATCH_EXECUTABLE}"
  TIMEOUT ${gui_workflow_timeout} LABELS "gui")

# The workflow built through the GUI's menus, Properties panel and input dialog, played by ParaView's
# own test player, with the Python trace recorded from the Tools menu; then its outputs and views
# against pvbatch's replays of that trace and of the GUI's saved state (test_gui_menus.py).
set(menus_output "${CMAKE_CURRENT_BINARY_DIR}/GUI.Menus")
# (The trace is saved into the folder from the GUI's file dialog, which needs it to exist: a fresh,
# empty one for each run.)
add_test(NAME GUI.MenusOutputFolder
  COMMAND sh -c "rm -rf \"$1\" && mkdir -p \"$1\"" sh "${menus_output}")
set_tests_properties(GUI.MenusOutputFolder PROPERTIES FIXTURES_SETUP gui_menus LABELS "gui")
add_test(NAME GUI.MenusBuildTheWorkflowAsItsTraceAndStateReplay
  COMMAND "${with_xvfb}" "${PARAVIEW_GUI_EXECUTABLE}" --dr
    "--plugin-search-paths=$<TARGET_FILE_DIR:AngioFusion>" --plugins=AngioFusion
    "--test-script=${CMAKE_CURRENT_SOURCE_DIR}/test_gui_menus.xml" "--test-directory=${menus_output}" --exit)
angiofusion_timeout(gui_menus_timeout 500)
set_tests_properties(GUI.MenusBuildTheWorkflowAsItsTraceAndStateReplay PROPERTIES
  ENVIRONMENT "AF_PLUGIN=$<TARGET_FILE:AngioFusion>;AF_SOURCE=${PROJECT_SOURCE_DIR};AF_OUTPUT=${menus_output};AF_PVBATCH=${PVBATCH_EXECUTABLE}"
  TIMEOUT ${gui_menus_timeout} LABELS "gui" FIXTURES_REQUIRED gui_menus)
