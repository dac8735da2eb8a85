// adaptsph run DECK [overrides]: validate the deck, then run it.
#include "cli.hpp"

#include <iostream>

namespace adaptsph::cli {

namespace {

int run_deck(const Invocation& call) {
  auto plan = plan_from(call);
  run(*plan, std::cout);
  return ok;
}

}  // namespace

Command run_command() {
  return {"run", "  run DECK [Block/sub/key=value ...]    validate the deck, then run it\n", nullptr, run_deck};
}

}  // namespace adaptsph::cli
