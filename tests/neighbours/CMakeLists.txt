# Neighbour search against brute force, determinism across threads, the update() criterion.
adaptsph_test(neighbour_tests SOURCES test_neighbours.cpp)
