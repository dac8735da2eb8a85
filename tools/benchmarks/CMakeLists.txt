# Micro-benchmarks (Google Benchmark, Debian package libbenchmark-dev). Not part of ctest: run
# them by hand, e.g. build/bin/bench_neighbours --benchmark_repetitions=5.
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(bench_neighbours neighbour_search_bench.cpp)
  target_link_libraries(bench_neighbours PRIVATE framework benchmark::benchmark)
else()
  message(STATUS "Google Benchmark not found: bench_neighbours is not built")
endif()
