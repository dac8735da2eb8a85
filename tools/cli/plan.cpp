// The deck loading that run and check share: the deck file, then the overrides, then the plan.
#include "cli.hpp"

#include <adaptsph/deck.hpp>

namespace adaptsph::cli {

std::unique_ptr<Plan> plan_from(const Invocation& call) {
  if (call.args.empty()) throw InputError(SourceLocation{}, "'adaptsph " + call.command + "' needs a deck file");
  Deck deck = parse_deck_file(call.args[0]);
  apply_overrides(deck, {call.args.begin() + 1, call.args.end()});
  return Plan::build(deck, call.registry, call.loader);
}

}  // namespace adaptsph::cli
