# A third-party AdaptSPH plugin, built against an installed AdaptSPH SDK:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<AdaptSPH install prefix>
#   cmake --build build
# The module library lands in build/modules/, which damped.deck names in its [Plugins] block.
cmake_minimum_required(VERSION 3.20)
project(AdaptSPHLinearDamping VERSION 1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# AdaptSPH::framework, adaptsph_add_module() and ADAPTSPH_MODULE_INSTALL_DIR.
find_package(AdaptSPH 0.1 REQUIRED)

adaptsph_add_module(linear_damping
  SOURCES linear_damping.cpp
  OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/modules)

# Optional: `cmake --install` puts the module into <prefix>/lib/adaptsph/modules, where adaptsph
# finds it without any [Plugins] path.
install(TARGETS linear_damping LIBRARY DESTINATION ${ADAPTSPH_MODULE_INSTALL_DIR})
