# The double-edge notched specimen's finite-element reference (decks/notched/fe-reference):
# tools/fe/notched_reference.py meshes the two coarser meshes again (Gmsh), solves them (CalculiX,
# plane strain, elastic and elastic-plastic) in a temporary directory and compares Kt, the von Mises
# concentration, the reaction force, the yield-onset displacement and the plastic zone with the
# stored values of the same meshes. Tolerance: each quantity's stored change from that mesh to the
# finest (its discretisation error, what a re-mesh by another Gmsh version can move it by), at least
# 0.5 % for Kt, 0.7 % for the von Mises ratios, 0.2 % for forces, a quarter root element for the
# plastic zone; plus equilibrium (ligament resultant = reaction to 1 %). See the script's --check.
# About 10 s on one core. Needs ccx and gmsh (Debian: calculix-ccx gmsh, in tools/setup.sh);
# without them the test is reported as skipped.
find_program(ADAPTSPH_FE_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)  # Debian's, as the script says
find_program(ADAPTSPH_FE_PYTHON NAMES python3)
find_program(ADAPTSPH_CCX ccx)
find_program(ADAPTSPH_GMSH gmsh)

if(ADAPTSPH_FE_PYTHON AND ADAPTSPH_CCX AND ADAPTSPH_GMSH)
  message(STATUS "Notched FE reference test: ${ADAPTSPH_GMSH}, ${ADAPTSPH_CCX}")
  add_test(NAME notched_fe_reference
    COMMAND ${ADAPTSPH_FE_PYTHON} ${PROJECT_SOURCE_DIR}/tools/fe/notched_reference.py
      --check ${PROJECT_SOURCE_DIR}/decks/notched/fe-reference --meshes 0.2,0.1
      --gmsh ${ADAPTSPH_GMSH} --ccx ${ADAPTSPH_CCX})
else()
  set(missing "")
  foreach(tool FE_PYTHON CCX GMSH)
    if(NOT ADAPTSPH_${tool})
      list(APPEND missing ${tool})
    endif()
  endforeach()
  string(REPLACE "FE_PYTHON" "python3" missing "${missing}")
  string(TOLOWER "${missing}" missing)
  string(REPLACE ";" ", " missing "${missing}")
  message(STATUS "Notched FE reference test: skipped, not found: ${missing} (Debian: apt-get install calculix-ccx gmsh)")
  add_test(NAME notched_fe_reference
    COMMAND sh -c "echo 'SKIP: not found: ${missing}; install the Debian packages calculix-ccx gmsh (tools/setup.sh)'; exit 77")
endif()
set_tests_properties(notched_fe_reference PROPERTIES
  SKIP_RETURN_CODE 77
  LABELS physics
  ENVIRONMENT "OMP_NUM_THREADS=1"   # one core: the machine is shared
  TIMEOUT 300)

# The SPH runs of the notched deck through the executable: where refinement starts (paper Fig. 8)
# and the field's symmetry per split pattern. Runs of about 10 s each; the yield onset (plastic deck) about 40 s.
add_executable(notched_tests test_notched.cpp)
target_link_libraries(notched_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(notched_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(notched_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_adaptivity)
gtest_discover_tests(notched_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS physics TIMEOUT 300 COST 40
  DISCOVERY_TIMEOUT 60)

# The paper's adaptive model against FE (issue: the peak root stress and the stress concentration
# factor within a stated tolerance of FE, and at least as close as the uniform lattice it refines):
# notched-vs-fe.study runs the two cases (about 20 s on one core), notched_compare.py --check
# compares them with the stored CalculiX result (its tolerances and where they come from are at the
# top of the script). Needs Debian's python3 with python3-vtk9 (libvtk9-dev brings it) for the .vtp files.
execute_process(COMMAND ${ADAPTSPH_FE_PYTHON} -c "import numpy, vtkmodules.vtkIOXML"
                RESULT_VARIABLE notched_python_rc OUTPUT_QUIET ERROR_QUIET)
if(ADAPTSPH_FE_PYTHON AND notched_python_rc EQUAL 0)
  add_test(NAME notched_vs_fe_runs
    COMMAND $<TARGET_FILE:adaptsph> study ${CMAKE_CURRENT_SOURCE_DIR}/notched-vs-fe.study
      -o ${CMAKE_CURRENT_BINARY_DIR}/notched-vs-fe -j 1)
  set_tests_properties(notched_vs_fe_runs PROPERTIES
    FIXTURES_SETUP notched_vs_fe LABELS physics TIMEOUT 600 COST 40
    ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1")
  add_test(NAME notched_vs_fe
    COMMAND ${ADAPTSPH_FE_PYTHON} ${PROJECT_SOURCE_DIR}/tools/plot/notched_compare.py
      ${CMAKE_CURRENT_BINARY_DIR}/notched-vs-fe --check)
  set_tests_properties(notched_vs_fe PROPERTIES FIXTURES_REQUIRED notched_vs_fe LABELS physics TIMEOUT 120)
else()
  add_test(NAME notched_vs_fe
    COMMAND sh -c "echo 'SKIP: needs python3 with numpy and vtkmodules (Debian: python3-vtk9)'; exit 77")
  set_tests_properties(notched_vs_fe PROPERTIES SKIP_RETURN_CODE 77 LABELS physics)
endif()
