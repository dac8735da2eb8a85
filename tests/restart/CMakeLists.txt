# Checkpoint and restart through the executable (issue 17): a run of 2N steps against N steps, a
# checkpoint, a restart and N more, byte for byte, with one and two threads, for an elastic-plastic
# scene, an adaptive one that refines and coarsens across the checkpoint, and a contact scene with a
# rigid body; the settings a restart may change; bad checkpoints refused with nothing overwritten;
# SIGTERM stopping a run with a checkpoint it continues from. The test reads the checkpoints with
# HDF5's C API and writes foreign and altered ones with it. About a minute on one core.
add_executable(restart_tests test_restart.cpp)
target_include_directories(restart_tests PRIVATE ${HDF5_C_INCLUDE_DIRS})
target_link_libraries(restart_tests PRIVATE GTest::gtest GTest::gtest_main ${HDF5_C_LIBRARIES})
# The tests set the environment of every run themselves (one module index inside the build tree,
# no user modules: ADAPTSPH_TEST_ENV): through gtest_discover_tests' PROPERTIES its two entries
# would become two arguments and shift the properties after them.
target_compile_definitions(restart_tests PRIVATE
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>"
  ADAPTSPH_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/test-cache")
add_dependencies(restart_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_adaptivity adaptsph_contact)
# Named restart.<suite>.<test> in CTest, so that `ctest -R restart` selects them all.
gtest_discover_tests(restart_tests TEST_PREFIX "restart."
  PROPERTIES LABELS restart TIMEOUT 300
  DISCOVERY_TIMEOUT 60)
