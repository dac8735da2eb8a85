#pragma once
// The refinement driver the framework adds for decks with [Refinement]: it asks the criteria,
// applies the limits, and splits the marked particles with the deck's pattern.
#include <adaptsph/refinement.hpp>

#include <memory>
#include <string>
#include <vector>

namespace adaptsph {

/// The [Refinement] block: how criteria combine, groups, limits.
const Schema& refinement_schema();

/// Runs at stage refinement. `params` (validated against refinement_schema()) must outlive it.
/// Throws InputError when the pattern cannot be made for this kernel and dimension.
std::unique_ptr<Module> make_refinement(const Params& params, std::vector<const RefinementCriterion*> criteria,
                                        const RefinementPatternModule& pattern, const KernelModule& kernel,
                                        const std::string& kernel_name, int dimension);

}  // namespace adaptsph
