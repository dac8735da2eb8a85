# adaptsph_add_module(<target> SOURCES ...) builds a module library that the adaptsph loader
# finds on its search path. The same function serves in-tree modules and out-of-tree plugins.
function(adaptsph_add_module target)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET AdaptSPH::framework)
    target_link_libraries(${target} PRIVATE AdaptSPH::framework ${ARG_LIBRARIES})
  else()
    target_link_libraries(${target} PRIVATE framework ${ARG_LIBRARIES})
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX "lib"
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  endif()
endfunction()
