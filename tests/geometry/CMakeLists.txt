# Lattice generators (square, hexagonal, fcc), holes cut with 'remove', region groups, bad input.
adaptsph_test(geometry_tests SOURCES test_geometry.cpp)
add_dependencies(geometry_tests adaptsph_geometry adaptsph_conditions adaptsph_integrators)
