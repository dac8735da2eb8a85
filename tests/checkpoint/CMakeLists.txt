# A checkpoint read with h5py as docs/checkpoint.md shows (the layout it documents, values that
# agree with the run). Needs Debian's python3 with python3-h5py (tools/setup.sh); skipped without.
find_program(ADAPTSPH_CHECKPOINT_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME checkpoint_read_with_h5py
  COMMAND ${ADAPTSPH_CHECKPOINT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/read_with_h5py.py
    --exe $<TARGET_FILE:adaptsph> --deck ${PROJECT_SOURCE_DIR}/decks/verification/tension-plastic.deck
    --out ${CMAKE_CURRENT_BINARY_DIR}/h5py-output)
set_tests_properties(checkpoint_read_with_h5py PROPERTIES
  SKIP_RETURN_CODE 77 TIMEOUT 120 ENVIRONMENT "${ADAPTSPH_TEST_ENV};OMP_NUM_THREADS=1")
