#pragma once
// The walk over a deck's blocks that finds its modules (deck_layout() in setup.hpp says which
// blocks exist).
#include <adaptsph/deck.hpp>
#include <adaptsph/diagnostics.hpp>

#include <string>
#include <vector>

namespace adaptsph {

/// A block that holds one module, and the category its place in the deck gives it.
struct ModuleBlock {
  const DeckBlock* block;
  std::string category;
};

/// Walks the blocks below `b` and finds each module block; layout errors go into `diag`.
void collect_module_blocks(const DeckBlock& b, std::vector<ModuleBlock>& found, Diagnostics& diag);
/// Module blocks may not contain sub-blocks (a module's parameters are flat).
void reject_sub_blocks(const DeckBlock& b, Diagnostics& diag);

}  // namespace adaptsph
