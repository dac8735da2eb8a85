# adaptsph-bench: end-to-end throughput on the fixed scenes block-2d.deck and block-3d.deck
# (compiled in), installed with the executable:
#   adaptsph-bench --scene all --threads 2 --repeat 5
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/block-2d.deck ADAPTSPH_BENCH_DECK_2D)
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/block-3d.deck ADAPTSPH_BENCH_DECK_3D)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS block-2d.deck block-3d.deck)  # re-embed on edit
configure_file(bench_decks.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/bench_decks.hpp @ONLY)
add_executable(adaptsph_bench adaptsph_bench.cpp)
target_include_directories(adaptsph_bench PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
target_link_libraries(adaptsph_bench PRIVATE framework)
set_target_properties(adaptsph_bench PROPERTIES OUTPUT_NAME adaptsph-bench
  INSTALL_RPATH "$ORIGIN/${bin_to_lib}" INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS adaptsph_bench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES block-2d.deck block-3d.deck DESTINATION ${CMAKE_INSTALL_DATADIR}/adaptsph/benchmarks)

# Micro-benchmarks (Google Benchmark, Debian package libbenchmark-dev). Not part of ctest: run
# them by hand, e.g. build/bin/bench_neighbours --benchmark_repetitions=5.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_neighbours neighbour_search_bench.cpp)
  target_link_libraries(bench_neighbours PRIVATE framework benchmark::benchmark)
  # The SPH force loop (continuity, momentum) and the cost of the scheduler's module dispatch.
  add_executable(bench_scheme scheme_bench.cpp)
  target_link_libraries(bench_scheme PRIVATE framework benchmark::benchmark)
  target_compile_definitions(bench_scheme PRIVATE ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
else()
  message(STATUS "Google Benchmark not found: bench_neighbours and bench_scheme are not built")
endif()
