#pragma once
// The coarsening driver the framework adds for decks with [Coarsening]: it asks the criteria,
// applies the safeguards, lets the strategy choose the sets and merges them.
#include <adaptsph/coarsening.hpp>

#include <memory>
#include <vector>

namespace adaptsph {

/// The [Coarsening] block: how criteria combine, groups, safeguards.
const Schema& coarsening_schema();

/// Runs at stage coarsening. `params` (validated against coarsening_schema()) must outlive it.
std::unique_ptr<Module> make_coarsening(const Params& params, std::vector<const CoarseningCriterion*> criteria,
                                        const CoarseningStrategy& strategy);

}  // namespace adaptsph
