# VTK headers stay inside this library.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML)
adaptsph_builtin_family(adaptsph_output SOURCES vtk_output.cpp history.cpp reduction.cpp summary.cpp LIBRARIES VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
