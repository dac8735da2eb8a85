# The paper's modified tensile test (decks/tensile-conservation/), run through the executable; VTK
# only reads the .vtp files the runs write. Label physics: full runs of seconds.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
add_executable(tensile_conservation_tests test_tensile_conservation.cpp)
target_link_libraries(tensile_conservation_tests PRIVATE GTest::gtest GTest::gtest_main VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
target_compile_definitions(tensile_conservation_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(tensile_conservation_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_adaptivity)
gtest_discover_tests(tensile_conservation_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1" LABELS physics TIMEOUT 300 COST 60
  DISCOVERY_TIMEOUT 60)
