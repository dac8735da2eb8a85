# Deck language tests: units, values and expressions, the parser, schema validation, and the
# malformed-deck corpus run through the real `adaptsph check`.
# Every test suite here is named Deck*, so `ctest -R '^Deck'` runs exactly these.

adaptsph_test(deck_units_test SOURCES test_units.cpp)
adaptsph_test(deck_values_test SOURCES test_values.cpp)
adaptsph_test(deck_parser_test SOURCES test_deck_parser.cpp)
adaptsph_test(deck_schema_test SOURCES test_schema.cpp)

# The malformed decks run through the adaptsph executable, which needs its module libraries.
adaptsph_test(deck_malformed_test SOURCES test_malformed_decks.cpp)
target_compile_definitions(deck_malformed_test PRIVATE
  ADAPTSPH_EXECUTABLE="$<TARGET_FILE:adaptsph>"
  ADAPTSPH_MALFORMED_DIR="${CMAKE_CURRENT_SOURCE_DIR}/malformed"
  ADAPTSPH_TEST_CACHE_DIR="${CMAKE_BINARY_DIR}/test-cache")
add_dependencies(deck_malformed_test adaptsph adaptsph_geometry adaptsph_conditions adaptsph_integrators
  adaptsph_output)
# Adding or editing a malformed deck re-runs test discovery (the list is read at run time).
file(GLOB ADAPTSPH_MALFORMED_DECKS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/malformed/*.deck)
set_source_files_properties(test_malformed_decks.cpp PROPERTIES OBJECT_DEPENDS "${ADAPTSPH_MALFORMED_DECKS}")
