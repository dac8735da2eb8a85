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
add_dependencies(framework_tests adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output)

# The command line as a user runs it: list, describe, check, run, docs.
adaptsph_test(cli_tests SOURCES test_cli.cpp)
target_compile_definitions(cli_tests PRIVATE ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(cli_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators adaptsph_output)
