# decks/taylor-bar/taylor-bar.deck through the adaptsph executable at a coarse resolution: a run of
# tens of seconds, labelled 'physics' like tests/physics.
add_executable(taylor_bar_tests test_taylor_bar.cpp)
target_link_libraries(taylor_bar_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(taylor_bar_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(taylor_bar_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_contact)
gtest_discover_tests(taylor_bar_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS physics TIMEOUT 300 COST 130
  DISCOVERY_TIMEOUT 60)
