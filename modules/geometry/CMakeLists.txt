adaptsph_builtin_family(adaptsph_geometry SOURCES box.cpp region_group.cpp)
