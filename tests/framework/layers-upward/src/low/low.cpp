// Wrong on purpose: the lower layer reaches up.
#include <adaptsph/high.hpp>
