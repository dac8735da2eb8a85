#pragma once
// The framework is built with hidden visibility; this marks what modules and plugins may use.
#define ADAPTSPH_API __attribute__((visibility("default")))
