// adaptsph run DECK [overrides]: validate the deck, then run it, showing its progress.
#include "cli.hpp"
#include "progress.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <iostream>

namespace adaptsph::cli {

namespace {

/// Redrawn on a terminal, at most once a second; plain flushed lines into a file or pipe.
Progress::Options progress_options() {
  Progress::Options o;
  if (::isatty(STDOUT_FILENO)) {
    o.mode = Progress::Mode::redraw;
    winsize size{};
    if (::ioctl(STDOUT_FILENO, TIOCGWINSZ, &size) == 0) o.width = size.ws_col;
  }
  return o;
}

int run_deck(const Invocation& call) {
  auto plan = plan_from(call);
  Progress progress(std::cout, progress_options());
  // Stage output runs once before the first step and once after each.
  auto observe = [&](Stage stage, const Simulation& sim) {
    if (stage == Stage::output) progress.update(progress_sample(sim));
  };
  try {
    run(*plan, progress.log(), observe);
  } catch (...) {
    progress.finish();
    throw;
  }
  progress.finish();
  return ok;
}

}  // namespace

Command run_command() {
  return {"run", "  run DECK [Block/sub/key=value ...]    validate the deck, then run it\n", nullptr, run_deck};
}

}  // namespace adaptsph::cli
