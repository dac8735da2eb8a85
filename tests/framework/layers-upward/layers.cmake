# A two-layer table for the check_layers.cmake self-test: `high` uses `low`, and src/low/low.cpp
# includes a header of `high`, which the check must report.
set(LAYER_low_USES "")
set(LAYER_low_HEADERS "low.hpp")
set(LAYER_high_USES "low")
set(LAYER_high_HEADERS "high.hpp")
set(LAYERS "low;high")
