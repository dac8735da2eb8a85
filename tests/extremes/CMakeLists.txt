# The stability suite (docs/stability.md): small scenes at the ends of each axis, each run
# classified as stable, refused, stopped or wrong; no case may be wrong. The fast tier runs here
# (label 'extremes'); ADAPTSPH_EXTREMES=long ./extremes_tests runs the long tier too, and
# ADAPTSPH_EXTREMES_CSV=FILE writes the rows tools/plot/stability_map.py draws.
add_executable(extremes_tests test_extremes.cpp)
target_link_libraries(extremes_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(extremes_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(extremes_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_contact adaptsph_adaptivity)
gtest_discover_tests(extremes_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS extremes TIMEOUT 600 COST 80
  DISCOVERY_TIMEOUT 60)
