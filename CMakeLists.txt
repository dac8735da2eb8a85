cmake_minimum_required(VERSION 3.20)
project(AdaptSPH VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# Modules see only what they export; the framework marks its public API explicitly.
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)

option(ADAPTSPH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ADAPTSPH_BUILD_FUZZER "Build the libFuzzer deck-parser target (needs clang++)" ON)
# For the processor that builds it (-march=native: AVX2 or AVX-512, fused multiply-adds where it
# has them): the 3D benchmark scene 1.17 times as fast, 2D 1.08 (README, benchmarks). OFF for a
# binary to be run on other x86-64 machines. Results differ from an OFF build in the last bits.
option(ADAPTSPH_NATIVE "Compile for this machine's processor (-march=native)" ON)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(GNUInstallDirs)
# Module libraries live in their own directory so the loader can scan it.
set(ADAPTSPH_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/adaptsph/modules)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_compile_options(-Wall -Wextra)
# No errno from the math functions (nothing reads it): std::sqrt is then one instruction, without
# the branch to the library for a negative argument, and a loop of them is vectorised (the pair
# loops' kernel gradients). The results are the same.
add_compile_options(-fno-math-errno)
if(ADAPTSPH_NATIVE)
  include(CheckCXXCompilerFlag)
  check_cxx_compiler_flag(-march=native ADAPTSPH_HAS_MARCH_NATIVE)
  if(ADAPTSPH_HAS_MARCH_NATIVE)
    add_compile_options(-march=native)
  else()
    message(STATUS "ADAPTSPH_NATIVE: the compiler does not take -march=native; building for its default target")
  endif()
endif()
# GCC 12 reports -Wrestrict for plain std::string concatenation (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

find_package(OpenMP REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS program_options)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
enable_language(C)                          # FindHDF5 probes the C library with a C program
find_package(HDF5 REQUIRED COMPONENTS C)   # checkpoint files (framework/src/run/checkpoint.cpp)
find_path(MUPARSER_INCLUDE_DIR muParser.h REQUIRED)
find_library(MUPARSER_LIBRARY muparser REQUIRED)

include(cmake/AdaptSPHModule.cmake)

add_subdirectory(framework)
add_subdirectory(modules)
add_subdirectory(tools)

if(ADAPTSPH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

# --- install: executable, modules, framework library and headers, CMake package ---
# <prefix>/bin/adaptsph                    RPATH $ORIGIN/../lib (tools/CMakeLists.txt)
# <prefix>/lib/libadaptsph.so*             the framework (framework/CMakeLists.txt)
# <prefix>/lib/adaptsph/modules/*.so       built-in module families (modules/CMakeLists.txt)
# <prefix>/include/adaptsph/*.hpp          the framework headers
# <prefix>/lib/cmake/AdaptSPH/             find_package(AdaptSPH): AdaptSPH::framework, adaptsph_add_module
# <prefix>/share/adaptsph/decks/           the example decks
include(CMakePackageConfigHelpers)
set(ADAPTSPH_CMAKE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/AdaptSPH)
install(EXPORT AdaptSPHTargets NAMESPACE AdaptSPH:: DESTINATION ${ADAPTSPH_CMAKE_INSTALL_DIR})
configure_package_config_file(cmake/AdaptSPHConfig.cmake.in
  ${CMAKE_BINARY_DIR}/AdaptSPHConfig.cmake
  INSTALL_DESTINATION ${ADAPTSPH_CMAKE_INSTALL_DIR}
  PATH_VARS ADAPTSPH_MODULE_INSTALL_DIR CMAKE_INSTALL_BINDIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/AdaptSPHConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/AdaptSPHConfig.cmake ${CMAKE_BINARY_DIR}/AdaptSPHConfigVersion.cmake
  cmake/AdaptSPHModule.cmake
  DESTINATION ${ADAPTSPH_CMAKE_INSTALL_DIR})
install(DIRECTORY decks/ DESTINATION ${CMAKE_INSTALL_DATADIR}/adaptsph/decks FILES_MATCHING PATTERN "*.deck")
