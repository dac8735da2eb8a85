#pragma once
// An upper layer.
#include <adaptsph/low.hpp>
