# Each family of built-in modules is one library in the module directory beside the framework
# library, the same layout in the build tree and the install prefix.
set(module_dir ${CMAKE_BINARY_DIR}/lib/adaptsph/modules)
function(adaptsph_builtin_family target)
  adaptsph_add_module(${target} OUTPUT_DIRECTORY ${module_dir} ${ARGN})
  install(TARGETS ${target} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/adaptsph/modules)
endfunction()

add_subdirectory(geometry)
add_subdirectory(conditions)
add_subdirectory(integrators)
add_subdirectory(output)
