# A run's output opened with ParaView the way a user would: pvbatch runs check_pvd.py
# (paraview.simple, PVDReader, UpdatePipeline per time step, servermanager.Fetch) on the .pvd the
# thrown-block deck (decks/verification) writes, and checks time steps, array names, point count and values.
#
# Needs pvbatch with ParaView's Python package (Debian: paraview python3-paraview). On Debian 12,
# python3-paraview conflicts with python3-vtk9, which libvtk9-dev (needed to build AdaptSPH)
# depends on, so both cannot be installed together; unpack python3-paraview somewhere
# (apt-get download python3-paraview && dpkg-deb -x python3-paraview_*.deb DIR) and point
# ADAPTSPH_PARAVIEW_PYTHONPATH at DIR/usr/lib/python3/dist-packages.
find_program(PVBATCH pvbatch)
set(ADAPTSPH_PARAVIEW_PYTHONPATH "" CACHE PATH
    "directory put first on pvbatch's PYTHONPATH (ParaView's Python package when it is not installed system-wide)")

if(NOT PVBATCH)
  message(STATUS "ParaView test: skipped, pvbatch not found (install the Debian packages paraview python3-paraview)")
  return()
endif()

set(pv_env "")
if(ADAPTSPH_PARAVIEW_PYTHONPATH)
  set(pv_env "PYTHONPATH=${ADAPTSPH_PARAVIEW_PYTHONPATH}")
endif()

# pvbatch without ParaView's Python package cannot run any script: find out now, not at test time.
if(NOT DEFINED ADAPTSPH_PVBATCH_WORKS OR NOT ADAPTSPH_PVBATCH_PROBED STREQUAL "${PVBATCH}|${ADAPTSPH_PARAVIEW_PYTHONPATH}")
  execute_process(
    COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY ${pv_env}
            ${PVBATCH} --force-offscreen-rendering ${CMAKE_CURRENT_SOURCE_DIR}/check_pvd.py --probe
    RESULT_VARIABLE probe_rc OUTPUT_VARIABLE probe_out ERROR_VARIABLE probe_err TIMEOUT 120)
  if(probe_rc EQUAL 0 AND probe_out MATCHES "paraview.simple ok")
    set(works ON)
  else()
    set(works OFF)
    string(REGEX REPLACE "\n+$" "" probe_err "${probe_err}")
    string(REGEX MATCH "[^\n]*$" probe_last "${probe_err}")
    set(ADAPTSPH_PVBATCH_ERROR "${probe_last}" CACHE INTERNAL "")
  endif()
  set(ADAPTSPH_PVBATCH_WORKS ${works} CACHE INTERNAL "")
  set(ADAPTSPH_PVBATCH_PROBED "${PVBATCH}|${ADAPTSPH_PARAVIEW_PYTHONPATH}" CACHE INTERNAL "")
endif()
if(NOT ADAPTSPH_PVBATCH_WORKS)
  message(STATUS "ParaView test: skipped, ${PVBATCH} cannot import paraview.simple (${ADAPTSPH_PVBATCH_ERROR}); "
                 "install python3-paraview or set ADAPTSPH_PARAVIEW_PYTHONPATH (see tests/paraview/CMakeLists.txt)")
  return()
endif()
message(STATUS "ParaView test: pvbatch ${PVBATCH}")

add_test(NAME paraview_thrown_block_pvd
  COMMAND ${CMAKE_COMMAND}
    -DADAPTSPH_EXE=$<TARGET_FILE:adaptsph>
    -DPVBATCH=${PVBATCH}
    -DDECK=${PROJECT_SOURCE_DIR}/decks/verification/thrown-block.deck
    -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/check_pvd.py
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/thrown-block-output
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_check.cmake)
set(pv_test_env ${ADAPTSPH_TEST_ENV})
if(pv_env)
  list(APPEND pv_test_env "${pv_env}")
endif()
set_tests_properties(paraview_thrown_block_pvd PROPERTIES
  LABELS paraview
  ENVIRONMENT "${pv_test_env}"
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:"  # as on a headless machine
  TIMEOUT 300)

# A mesh body's .pvd (output/body_vtk), opened the same way: triangles, time steps, the prescribed motion.
add_test(NAME paraview_body_pvd
  COMMAND ${CMAKE_COMMAND}
    -DADAPTSPH_EXE=$<TARGET_FILE:adaptsph>
    -DPVBATCH=${PVBATCH}
    -DDECK=${PROJECT_SOURCE_DIR}/decks/contact/plate-press.deck
    -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/check_body_pvd.py
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/plate-press-output
    -P ${CMAKE_CURRENT_SOURCE_DIR}/run_body_check.cmake)
set_tests_properties(paraview_body_pvd PROPERTIES
  LABELS paraview
  ENVIRONMENT "${pv_test_env}"
  ENVIRONMENT_MODIFICATION "DISPLAY=unset:"
  TIMEOUT 300)
