# Triangle-mesh bodies and penalty contact. The mesh geometry is a static library of its own so the
# tests can check it directly; VTK stays inside mesh_io.cpp and body_output.cpp.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOGeometry)
add_library(adaptsph_contact_geometry STATIC mesh.cpp mesh_io.cpp)
set_target_properties(adaptsph_contact_geometry PROPERTIES POSITION_INDEPENDENT_CODE ON
  CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_include_directories(adaptsph_contact_geometry PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(adaptsph_contact_geometry PUBLIC framework PRIVATE VTK::CommonCore VTK::CommonDataModel VTK::IOGeometry)
adaptsph_builtin_family(adaptsph_contact SOURCES mesh_bodies.cpp penalty_mesh.cpp body_output.cpp register.cpp
  LIBRARIES adaptsph_contact_geometry VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
