# Crash safety of the output files (issue 17): kill_outputs.py runs heavy-output.deck through the
# executable, kills it with SIGKILL at random moments while it writes, and checks that every file
# left under a visible name is complete (history.csv, the .pvd and the .vtp files it lists, the PNGs),
# with VTK's readers and, when pvbatch works (as probed by tests/paraview), with ParaView itself, and
# that the newest checkpoint restarts and continues history.csv.
# Needs Debian's python3 with vtkmodules (python3-vtk9, which libvtk9-dev brings).
find_program(ADAPTSPH_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(crash_python_ok OFF)
if(ADAPTSPH_SYSTEM_PYTHON)
  execute_process(COMMAND ${ADAPTSPH_SYSTEM_PYTHON} -c "import vtkmodules.vtkIOXML, vtkmodules.vtkIOImage"
                  RESULT_VARIABLE crash_python_rc OUTPUT_QUIET ERROR_QUIET)
  if(crash_python_rc EQUAL 0)
    set(crash_python_ok ON)
  endif()
endif()

if(NOT crash_python_ok)
  add_test(NAME crash_kill_outputs
    COMMAND sh -c "echo 'SKIP: needs /usr/bin/python3 with vtkmodules (Debian: python3-vtk9)'; exit 77")
  set_tests_properties(crash_kill_outputs PROPERTIES SKIP_RETURN_CODE 77 LABELS crash)
  return()
endif()

set(crash_pvbatch "")
if(PVBATCH AND ADAPTSPH_PVBATCH_WORKS)
  set(crash_pvbatch --pvbatch ${PVBATCH})
  if(ADAPTSPH_PARAVIEW_PYTHONPATH)
    list(APPEND crash_pvbatch --pvbatch-pythonpath ${ADAPTSPH_PARAVIEW_PYTHONPATH})
  endif()
else()
  message(STATUS "Crash test: its ParaView part is skipped (no working pvbatch, see tests/paraview/CMakeLists.txt)")
endif()

add_test(NAME crash_kill_outputs
  COMMAND ${ADAPTSPH_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/kill_outputs.py
    --exe $<TARGET_FILE:adaptsph>
    --deck ${CMAKE_CURRENT_SOURCE_DIR}/heavy-output.deck
    --out ${CMAKE_CURRENT_BINARY_DIR}/kills
    --runs 8
    ${crash_pvbatch})
set_tests_properties(crash_kill_outputs PROPERTIES
  LABELS crash
  ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1"
  TIMEOUT 300
  COST 30)
