# adaptsph study: Richardson extrapolation and the measures as units; study files read in-process
# (their errors, before anything runs); and studies run through the executable: the plate's
# extrapolated period against the Timoshenko value, resuming, a case that stops.
adaptsph_test(study_tests SOURCES test_richardson.cpp test_measures.cpp test_study_file.cpp LIBRARIES adaptsph_cli)
add_dependencies(study_tests adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output
  adaptsph_solid adaptsph_kernels)

add_executable(study_run_tests test_study_run.cpp)
target_link_libraries(study_run_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(study_run_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(study_run_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels)
gtest_discover_tests(study_run_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS physics TIMEOUT 600 COST 120
  DISCOVERY_TIMEOUT 60)
