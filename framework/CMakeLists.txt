add_library(framework SHARED
  src/deck.cpp
  src/diagnostics.cpp
  src/groups.cpp
  src/module.cpp
  src/module_loader.cpp
  src/particles.cpp
  src/reference.cpp
  src/registry.cpp
  src/scheduler.cpp
  src/schema.cpp
  src/setup.cpp
  src/units.cpp
  src/values.cpp)
add_library(AdaptSPH::framework ALIAS framework)
set_target_properties(framework PROPERTIES OUTPUT_NAME adaptsph EXPORT_NAME framework
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(framework PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(framework PRIVATE ${MUPARSER_INCLUDE_DIR})
target_link_libraries(framework
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE ${MUPARSER_LIBRARY} Boost::headers ${CMAKE_DL_LIBS})

install(TARGETS framework EXPORT AdaptSPHTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/adaptsph DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
