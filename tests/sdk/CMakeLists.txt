# The out-of-tree plugin test: installs this build into a temporary prefix, builds
# plugins/linear_damping against it with find_package(AdaptSPH), and runs the installed adaptsph
# on the plugin's deck (out_of_tree.sh says what it checks).
#
# It installs what the main build produced, so it needs the build to be complete: run ctest
# after `make`, as always in this project. It works in its own directory under the build tree,
# deleted when it passes and kept for inspection when it fails.
find_program(BASH_PROGRAM bash REQUIRED)
add_test(NAME sdk_out_of_tree_plugin
  COMMAND ${BASH_PROGRAM} ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.sh
          ${CMAKE_COMMAND} ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR}
          ${CMAKE_CURRENT_BINARY_DIR}/out_of_tree ${CMAKE_CXX_COMPILER})
set_tests_properties(sdk_out_of_tree_plugin PROPERTIES
  LABELS sdk
  TIMEOUT 600
  COST 70
  # The test's own module-index cache and search path (the script sets them again).
  ENVIRONMENT "${ADAPTSPH_TEST_ENV}")
