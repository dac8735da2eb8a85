# Verification against analytic references: decks in decks/verification/ run through the adaptsph
# executable the way a user runs them, their output compared with the analytic value. VTK is linked
# here only to read the .vtp files the runs write.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
add_executable(physics_tests test_physics.cpp)
target_link_libraries(physics_tests PRIVATE GTest::gtest GTest::gtest_main VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(physics_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(physics_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output
  adaptsph_solid adaptsph_kernels)
# Each test is a full run of seconds to tens of seconds: label them 'physics' (ctest -L physics, or -LE physics
# to leave them out). A high COST starts them early.
gtest_discover_tests(physics_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV}" LABELS physics TIMEOUT 300 COST 100
  DISCOVERY_TIMEOUT 60)
