# The commands, one file each (cli/commands.cpp lists them), in a library of their own so the
# tests can call the parts that need no process (tests/framework/CMakeLists.txt).
add_library(adaptsph_cli STATIC
  cli/commands.cpp cli/options.cpp cli/plan.cpp cli/pattern_query.cpp
  cli/run.cpp cli/check.cpp cli/list.cpp cli/describe.cpp cli/docs.cpp cli/pattern.cpp cli/pattern_map.cpp
  cli/help.cpp cli/version.cpp cli/progress.cpp cli/estimate.cpp cli/plot_script.cpp cli/study.cpp
  # adaptsph study: the study file, its cases' runs, their quantities and results
  study/study_file.cpp study/series.cpp study/richardson.cpp study/runner.cpp study/results.cpp)
target_include_directories(adaptsph_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cli ${CMAKE_CURRENT_SOURCE_DIR}/study)
target_link_libraries(adaptsph_cli PUBLIC framework Boost::program_options PRIVATE OpenMP::OpenMP_CXX)
target_compile_definitions(adaptsph_cli PRIVATE ADAPTSPH_VERSION="${PROJECT_VERSION}"
  ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(adaptsph cli/main.cpp)
target_link_libraries(adaptsph PRIVATE adaptsph_cli)
# Installed binaries find the framework library relative to themselves (a relocatable prefix);
# libraries from outside the system directories (Boost, say) stay on the RPATH.
file(RELATIVE_PATH bin_to_lib /${CMAKE_INSTALL_BINDIR} /${CMAKE_INSTALL_LIBDIR})
set_target_properties(adaptsph PROPERTIES INSTALL_RPATH "$ORIGIN/${bin_to_lib}" INSTALL_RPATH_USE_LINK_PATH ON)
install(TARGETS adaptsph RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# `adaptsph pattern-map` draws its picture with this script (share/adaptsph beside bin/).
install(FILES plot/pattern_map.py plot/study.py DESTINATION ${CMAKE_INSTALL_DATADIR}/adaptsph)

add_subdirectory(benchmarks)  # adaptsph-bench (installed) and micro-benchmarks (Google Benchmark); not run by ctest
