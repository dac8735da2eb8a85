# output/picture through the executable: the PNG files, their colours, the rim of refined particles
# and the input errors. VTK's PNG reader decodes the pictures.
find_package(VTK 9 REQUIRED COMPONENTS CommonCore CommonDataModel IOImage)
adaptsph_test(picture_output_tests SOURCES test_picture_output.cpp
  LIBRARIES VTK::CommonCore VTK::CommonDataModel VTK::IOImage)
target_compile_definitions(picture_output_tests PRIVATE ADAPTSPH_EXE="$<TARGET_FILE:adaptsph>")
add_dependencies(picture_output_tests adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output adaptsph_solid adaptsph_kernels adaptsph_adaptivity)
