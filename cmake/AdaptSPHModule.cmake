# adaptsph_add_module(<target> SOURCES ... [LIBRARIES ...] [OUTPUT_DIRECTORY dir])
#
# Builds a module library (a MODULE library, lib<target>.so) that the adaptsph loader finds on
# its search path: the module directory beside libadaptsph.so, ADAPTSPH_MODULE_PATH, --module-path
# or a deck's [Plugins] paths. The same function serves the built-in modules (in the AdaptSPH
# source tree, linking the `framework` target) and out-of-tree plugins (after
# find_package(AdaptSPH), linking the imported AdaptSPH::framework).
#
#   SOURCES           the module's sources; one of them ends with ADAPTSPH_PLUGIN(register_fn)
#   LIBRARIES         further libraries, linked privately (they stay inside the module)
#   OUTPUT_DIRECTORY  where the library is built (default: CMAKE_LIBRARY_OUTPUT_DIRECTORY or the
#                     current binary directory)
function(adaptsph_add_module target)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "adaptsph_add_module(${target}): unknown arguments '${ARG_UNPARSED_ARGUMENTS}'")
  endif()
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "adaptsph_add_module(${target}): no SOURCES given")
  endif()
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET AdaptSPH::framework)
    target_link_libraries(${target} PRIVATE AdaptSPH::framework ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE framework ${ARG_LIBRARIES})
  endif()
  # The language standard and the compiler are part of the build fingerprint the loader checks
  # (plugin.hpp): a module must be built like the framework, or adaptsph refuses to load it.
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_STANDARD 20
    CXX_STANDARD_REQUIRED ON
    POSITION_INDEPENDENT_CODE ON
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  endif()
  # Out of tree: warn at configure time rather than fail at load time.
  if(DEFINED ADAPTSPH_CXX_COMPILER_ID)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL ADAPTSPH_CXX_COMPILER_ID
       OR NOT CMAKE_CXX_COMPILER_VERSION VERSION_EQUAL ADAPTSPH_CXX_COMPILER_VERSION)
      message(WARNING
        "adaptsph_add_module(${target}): AdaptSPH was built with ${ADAPTSPH_CXX_COMPILER_ID} "
        "${ADAPTSPH_CXX_COMPILER_VERSION}, this project uses ${CMAKE_CXX_COMPILER_ID} "
        "${CMAKE_CXX_COMPILER_VERSION}. adaptsph will refuse to load the module ('built with a "
        "different toolchain'); configure with -DCMAKE_CXX_COMPILER=${ADAPTSPH_CXX_COMPILER}.")
    endif()
  endif()
endfunction()
