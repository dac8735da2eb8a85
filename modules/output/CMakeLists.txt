# VTK headers stay inside this library (IOImage: the PNG writer of output/picture).
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOXML IOImage)
adaptsph_builtin_family(adaptsph_output SOURCES vtk_output.cpp history.cpp reduction.cpp summary.cpp picture_output.cpp checkpoint_output.cpp
  LIBRARIES VTK::CommonCore VTK::CommonDataModel VTK::IOXML VTK::IOImage)
