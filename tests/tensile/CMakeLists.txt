# The ordinary tensile test (decks/tensile), run through the executable with and without adaptivity.
add_executable(tensile_tests test_tensile.cpp)
target_link_libraries(tensile_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(tensile_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(tensile_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output
  adaptsph_solid adaptsph_kernels adaptsph_adaptivity)
# One thread: on a loaded 2-core machine the OpenMP loops of a 2 700-particle run wait on each
# other far longer than they compute (a 100 s run took 500 s with two threads).
# COST: CTest starts the tests with the highest cost first, so on a clean machine (no timing from
# an earlier run) the longest runs do not start last and leave one core idle; roughly seconds.
gtest_discover_tests(tensile_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS physics TIMEOUT 900 COST 300
  DISCOVERY_TIMEOUT 60)
