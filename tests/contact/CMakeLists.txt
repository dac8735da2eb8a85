# Mesh geometry (closest points, features, BVH, files, generated shapes) linked directly; bad decks
# and the physics decks in decks/contact/ run through the adaptsph executable.
adaptsph_test(contact_tests SOURCES test_mesh.cpp test_contact_input.cpp LIBRARIES adaptsph_contact_geometry)
target_compile_definitions(contact_tests PRIVATE ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(contact_tests adaptsph adaptsph_contact adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output)

add_executable(contact_physics_tests test_contact_physics.cpp)
target_link_libraries(contact_physics_tests PRIVATE GTest::gtest GTest::gtest_main)
target_compile_definitions(contact_physics_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}" ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(contact_physics_tests adaptsph adaptsph_contact adaptsph_geometry adaptsph_conditions
  adaptsph_integrators adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_adaptivity)
# A high COST starts them early (the torus takes minutes). Not pinned to one thread: the 3D torus
# run needs both cores (it timed out at 300 s on one thread of a loaded machine).
gtest_discover_tests(contact_physics_tests
  PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV}" LABELS physics TIMEOUT 300 COST 200
  DISCOVERY_TIMEOUT 60)
