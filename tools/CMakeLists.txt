add_executable(adaptsph adaptsph.cpp)
target_link_libraries(adaptsph PRIVATE framework Boost::program_options)
target_compile_definitions(adaptsph PRIVATE ADAPTSPH_VERSION="${PROJECT_VERSION}")
# Installed binaries find the framework library relative to themselves.
set_target_properties(adaptsph PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS adaptsph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
