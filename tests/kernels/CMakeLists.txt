# The kernel modules, loaded from the built library the way a deck loads them, and their tables.
adaptsph_test(kernel_tests SOURCES test_kernels.cpp)
add_dependencies(kernel_tests adaptsph_kernels)
# cli_tests compares `adaptsph docs` with docs/modules.md, which lists the kernels.
add_dependencies(cli_tests adaptsph_kernels)
