#pragma once
// What `pattern` and `pattern-map` share: their common options, and the kernel and pattern they
// name, loaded and checked the way a deck's [Kernel] and [Refinement/Pattern] blocks are.
#include "cli.hpp"

#include <adaptsph/refinement.hpp>

#include <memory>
#include <string>

namespace adaptsph::cli {

/// --kernel, --pattern, --centre, --dimension, --masses.
void add_pattern_options(po::options_description& opts);

struct PatternQuery {
  std::unique_ptr<Params> params = std::make_unique<Params>();  // declared first: outlives the module
  ModulePtr module;
  const KernelModule* kernel = nullptr;
  std::string kernel_name, pattern;
  int dimension = 2;
  bool centre = false;
};

/// The kernel and pattern of the command line; throws InputError when either is missing or unknown.
PatternQuery pattern_query(const Invocation& call);

/// "hexagonal pattern with centre, 2D, kernel gaussian"
std::string label(const PatternQuery& q);

/// Throws unless 0 < eps < the kernel's support.
void check_eps(const PatternQuery& q, double eps);

}  // namespace adaptsph::cli
