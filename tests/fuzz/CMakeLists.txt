# libFuzzer target for the deck parser (fuzz_deck.cpp), built with clang++ beside the main build.
#
# The main build may use another compiler (g++), so the fuzzer is compiled by custom commands:
# each parser source is compiled with -fsanitize=fuzzer,address,undefined into its own object
# (rebuilt when the source or a header it includes changes), then linked against muParser.
#
# Tests:
#   deck_fuzzer       fuzzes for 60 s from the seed corpus (label "fuzz"); fails on any crash,
#                     leak, hang (> 10 s per input), undefined behaviour or stray exception.
#   fuzz_regressions  replays every file in regressions/ once, so a fixed bug stays fixed.
#
# By hand:  make fuzz_deck && tests/fuzz/fuzz_deck -dict=<src>/tests/fuzz/deck.dict tests/fuzz/corpus

if(NOT ADAPTSPH_BUILD_FUZZER)
  message(STATUS "deck fuzzer: disabled (ADAPTSPH_BUILD_FUZZER=OFF)")
  return()
endif()

find_program(ADAPTSPH_CLANGXX NAMES clang++ clang++-14 clang++-15 clang++-16
  DOC "clang++ used to build the libFuzzer deck-parser target")
if(NOT ADAPTSPH_CLANGXX)
  message(STATUS "deck fuzzer: skipped - clang++ not found "
                 "(install the Debian packages clang and libclang-rt-14-dev, or set ADAPTSPH_CLANGXX)")
  return()
endif()

set(FUZZ_FLAGS -std=c++20 -g -O1 -fsanitize=fuzzer,address,undefined
               # undefined behaviour is a finding: stop at the first report instead of carrying on
               -fno-sanitize-recover=all -fno-omit-frame-pointer)

# Does this clang++ have the libFuzzer and sanitizer runtimes (libclang-rt-*-dev)?
set(_probe_dir ${CMAKE_CURRENT_BINARY_DIR}/probe)
file(MAKE_DIRECTORY ${_probe_dir})
file(WRITE ${_probe_dir}/probe.cpp
  "#include <cstddef>\n#include <cstdint>\n"
  "extern \"C\" int LLVMFuzzerTestOneInput(const std::uint8_t*, std::size_t) { return 0; }\n")
execute_process(
  COMMAND ${ADAPTSPH_CLANGXX} ${FUZZ_FLAGS} ${_probe_dir}/probe.cpp -o ${_probe_dir}/probe
  RESULT_VARIABLE _probe_result OUTPUT_VARIABLE _probe_out ERROR_VARIABLE _probe_out)
if(NOT _probe_result EQUAL 0)
  string(STRIP "${_probe_out}" _probe_out)
  message(STATUS "deck fuzzer: skipped - ${ADAPTSPH_CLANGXX} cannot link -fsanitize=fuzzer,address,undefined "
                 "(install libclang-rt-14-dev for clang 14): ${_probe_out}")
  return()
endif()
message(STATUS "deck fuzzer: building fuzz_deck with ${ADAPTSPH_CLANGXX}")

set(FUZZ_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_deck.cpp
  ${PROJECT_SOURCE_DIR}/framework/src/input/deck.cpp
  ${PROJECT_SOURCE_DIR}/framework/src/input/diagnostics.cpp
  ${PROJECT_SOURCE_DIR}/framework/src/input/values.cpp
  ${PROJECT_SOURCE_DIR}/framework/src/input/units.cpp
  ${PROJECT_SOURCE_DIR}/framework/src/input/schema.cpp)
set(FUZZ_INCLUDES -I${PROJECT_SOURCE_DIR}/framework/include)
if(NOT MUPARSER_INCLUDE_DIR STREQUAL "/usr/include")  # never -I a system directory
  list(APPEND FUZZ_INCLUDES -I${MUPARSER_INCLUDE_DIR})
endif()
set(FUZZ_OBJ_DIR ${CMAKE_CURRENT_BINARY_DIR}/obj)
file(MAKE_DIRECTORY ${FUZZ_OBJ_DIR})

set(FUZZ_OBJECTS)
foreach(src IN LISTS FUZZ_SOURCES)
  get_filename_component(stem ${src} NAME_WE)
  set(obj ${FUZZ_OBJ_DIR}/${stem}.o)
  add_custom_command(
    OUTPUT ${obj}
    COMMAND ${ADAPTSPH_CLANGXX} ${FUZZ_FLAGS} ${FUZZ_INCLUDES} -MD -MF ${obj}.d -c ${src} -o ${obj}
    DEPENDS ${src}
    DEPFILE ${obj}.d
    COMMENT "fuzz_deck: compiling ${stem}.cpp with clang++ (fuzzer, ASan, UBSan)"
    VERBATIM)
  list(APPEND FUZZ_OBJECTS ${obj})
endforeach()

set(FUZZ_BIN ${CMAKE_CURRENT_BINARY_DIR}/fuzz_deck)
add_custom_command(
  OUTPUT ${FUZZ_BIN}
  COMMAND ${ADAPTSPH_CLANGXX} ${FUZZ_FLAGS} ${FUZZ_OBJECTS} ${MUPARSER_LIBRARY} -o ${FUZZ_BIN}
  DEPENDS ${FUZZ_OBJECTS}
  COMMENT "fuzz_deck: linking"
  VERBATIM)
add_custom_target(fuzz_deck ALL DEPENDS ${FUZZ_BIN})

# Seed corpus: the example decks and the malformed-deck tests, copied so fuzzing can add to it
# without touching the source tree. Regressions seed the run too (read-only, listed second).
file(GLOB FUZZ_SEEDS CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/decks/*.deck
  ${PROJECT_SOURCE_DIR}/tests/deck/malformed/*.deck)
set(FUZZ_CORPUS ${CMAKE_CURRENT_BINARY_DIR}/corpus)
file(MAKE_DIRECTORY ${FUZZ_CORPUS} ${CMAKE_CURRENT_BINARY_DIR}/artifacts)
if(FUZZ_SEEDS)
  file(COPY ${FUZZ_SEEDS} DESTINATION ${FUZZ_CORPUS})
endif()
file(GLOB FUZZ_REGRESSIONS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/*)

set(FUZZ_ENV
  "ASAN_OPTIONS=detect_leaks=1:handle_abort=1"
  "UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1")

add_test(NAME deck_fuzzer
  COMMAND ${FUZZ_BIN}
    -max_total_time=60 -timeout=10 -rss_limit_mb=2048 -max_len=4096
    -dict=${CMAKE_CURRENT_SOURCE_DIR}/deck.dict
    -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/artifacts/
    -print_final_stats=1
    ${FUZZ_CORPUS} ${CMAKE_CURRENT_SOURCE_DIR}/regressions)
set_tests_properties(deck_fuzzer PROPERTIES LABELS fuzz TIMEOUT 300 COST 60 ENVIRONMENT "${FUZZ_ENV}")

if(FUZZ_REGRESSIONS)
  # Files given one by one are replayed whole (no -max_len truncation) and never mutated.
  add_test(NAME fuzz_regressions
    COMMAND ${FUZZ_BIN} -timeout=10 -rss_limit_mb=2048 ${FUZZ_REGRESSIONS})
  set_tests_properties(fuzz_regressions PROPERTIES LABELS fuzz TIMEOUT 300 ENVIRONMENT "${FUZZ_ENV}")
endif()
