# Module libraries that are broken on purpose, one directory each, for the loader's error paths.
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/plugins)
set(test_plugins good wrong_abi old_abi wrong_fingerprint not_a_plugin unresolved duplicate_name
    duplicate_builtin throwing unknown_category)
foreach(p ${test_plugins})
  adaptsph_add_module(test_plugin_${p} SOURCES plugins/${p}.cpp OUTPUT_DIRECTORY ${test_plugin_dir}/${p})
endforeach()

adaptsph_test(framework_tests
  SOURCES test_registry.cpp test_module_loader.cpp test_scheduler.cpp test_particles.cpp test_run.cpp
          test_field_handles.cpp)
target_compile_definitions(framework_tests PRIVATE ADAPTSPH_TEST_PLUGIN_DIR="${test_plugin_dir}")
foreach(p ${test_plugins})
  add_dependencies(framework_tests test_plugin_${p})
endforeach()
add_dependencies(framework_tests adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output
  adaptsph_solid adaptsph_kernels)

# The command line as a user runs it: list, describe, check, run, docs, pattern options.
# The progress display is tested as a unit, with a clock the test sets (test_progress.cpp).
adaptsph_test(cli_tests SOURCES test_cli.cpp test_progress.cpp LIBRARIES adaptsph_cli)
target_compile_definitions(cli_tests PRIVATE ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(cli_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output
  adaptsph_solid adaptsph_kernels)

# The framework's layers (framework/CMakeLists.txt): every include points downwards. The second
# test shows the check reports an upward include (a two-layer fixture built to be wrong).
add_test(NAME framework_layers
  COMMAND ${CMAKE_COMMAND} -DTABLE=${PROJECT_BINARY_DIR}/framework/layers.cmake
          -DROOT=${PROJECT_SOURCE_DIR}/framework -P ${PROJECT_SOURCE_DIR}/framework/check_layers.cmake)
add_test(NAME framework_layers_reports_an_upward_include
  COMMAND ${CMAKE_COMMAND} -DTABLE=${CMAKE_CURRENT_SOURCE_DIR}/layers-upward/layers.cmake
          -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layers-upward -P ${PROJECT_SOURCE_DIR}/framework/check_layers.cmake)
set_tests_properties(framework_layers_reports_an_upward_include PROPERTIES
  PASS_REGULAR_EXPRESSION "src/low/low.cpp \\(layer low\\): includes adaptsph/high.hpp of layer 'high'")
