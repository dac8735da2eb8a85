// adaptsph check DECK [overrides]: validate only.
#include "cli.hpp"

#include <iostream>

namespace adaptsph::cli {

namespace {

int check(const Invocation& call) {
  auto plan = plan_from(call);
  std::cout << call.args[0] << ": ok (" << plan->modules.size() << " modules, " << plan->settings.dimension << "D)\n";
  return ok;
}

}  // namespace

Command check_command() {
  return {"check", "  check DECK [Block/sub/key=value ...]  validate only; exit 0 when the deck is good, 1 otherwise\n",
          nullptr, check};
}

}  // namespace adaptsph::cli
