#include <adaptsph/high.hpp>
#include "../low/low_private.hpp"
