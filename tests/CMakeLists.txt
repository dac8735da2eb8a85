find_package(GTest REQUIRED)
include(GoogleTest)

# Tests share one module-index cache inside the build tree, never the user's.
set(ADAPTSPH_TEST_ENV "ADAPTSPH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-cache;ADAPTSPH_MODULE_PATH=")

# adaptsph_test(<name> SOURCES ... [LIBRARIES ...]): one GoogleTest executable, its tests
# registered with CTest one by one.
function(adaptsph_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE framework GTest::gtest GTest::gtest_main ${ARG_LIBRARIES})
  target_compile_definitions(${name} PRIVATE
    ADAPTSPH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    ADAPTSPH_BINARY_DIR="${CMAKE_BINARY_DIR}"
    ADAPTSPH_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  gtest_discover_tests(${name} PROPERTIES ENVIRONMENT "${ADAPTSPH_TEST_ENV}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(deck)       # deck language, units, expressions, schemas, malformed decks
add_subdirectory(framework)  # registry, module loader, scheduler, command line, docs
add_subdirectory(kernels)    # SPH kernels: normalisation, gradients, support, table accuracy
add_subdirectory(neighbours) # neighbour search against brute force, update() criterion
add_subdirectory(geometry)   # lattices, holes, region groups
add_subdirectory(paraview)   # a run's .pvd opened with pvbatch the way a user would (label: paraview)
add_subdirectory(crash)      # output files a kill -9 leaves: complete and readable (label: crash); after paraview, whose pvbatch probe it uses
add_subdirectory(restart)    # checkpoint and restart through the executable: bit-identical continuation, bad checkpoints, SIGTERM (label: restart)
add_subdirectory(physics)    # verification against analytic references, runs of seconds (label: physics)
add_subdirectory(sdk)        # install + out-of-tree plugin
add_subdirectory(patterns)     # refinement patterns: offsets, optimised masses, the pattern tool
add_subdirectory(refinement)   # the refinement driver: criteria, child state, conservation
add_subdirectory(coarsening)   # merging: conservation, eq. 32, family restore, strategies, whole runs
add_subdirectory(adaptivity)   # rules adaptivity keeps (groups, damage, energy, identity) and the randomised invariants
add_subdirectory(tensile_conservation) # the paper's modified tensile test: conservation, Figs. 5b and 6 (label: physics)
add_subdirectory(johnson_cook) # Johnson-Cook flow stress and damage, adiabatic heating
add_subdirectory(contact)      # triangle meshes, rigid bodies, penalty contact
add_subdirectory(tensile)      # the ordinary tensile test, with and without refinement (label: physics)
add_subdirectory(taylor_bar)   # Taylor bar impact, 3D: Johnson-Cook, heating, penalty wall (label: physics)
add_subdirectory(notched)    # FE reference of the notched specimen: Gmsh + CalculiX (label: physics)
add_subdirectory(output)     # output/picture: PNG files, colours, refined rims, input errors
add_subdirectory(cutting)
add_subdirectory(extremes)   # the stability suite: the ends of each axis, none may end wrong (label: extremes)
add_subdirectory(checkpoint) # a checkpoint read with h5py, as docs/checkpoint.md shows
add_subdirectory(study)      # adaptsph study: its file, measures, extrapolation; studies run as a user does (label: physics)
add_subdirectory(fuzz)       # libFuzzer target for the deck parser
