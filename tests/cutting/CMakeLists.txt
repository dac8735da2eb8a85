# The orthogonal cutting scene (decks/cutting/orthogonal-cutting.deck) and the tool's friction
# (decks/cutting/friction-slide.deck) through the adaptsph executable, labelled 'physics' like
# tests/taylor_bar. The cut takes about 75 s on an idle core, up to 620 s on a busy one (the timeout leaves room).
add_executable(cutting_tests test_cutting.cpp test_friction.cpp)
target_link_libraries(cutting_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(cutting_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(cutting_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_contact adaptsph_adaptivity)
gtest_discover_tests(cutting_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS physics TIMEOUT 900 COST 120
  DISCOVERY_TIMEOUT 60)
