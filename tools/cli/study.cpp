// adaptsph study FILE [-j N] [--plot]: run a study's cases (docs/study.md), measure their
// quantities against their references, write study.csv, references.csv, study.md and the plots.
#include "cli.hpp"
#include "plot_script.hpp"

#include "results.hpp"
#include "runner.hpp"
#include "study.hpp"

#include <unistd.h>

#include <filesystem>
#include <iostream>

namespace adaptsph::cli {

namespace {

namespace fs = std::filesystem;

void options(po::options_description& opts) {
  opts.add_options()("jobs,j", po::value<int>()->value_name("N"), "run up to N cases at once (default 1)")(
      "plot", "only redraw the plots from the study's study.csv, running nothing")(
      "output,o", po::value<std::string>()->value_name("DIR"),
      "where the cases and results go (default: the study's output_directory, else <file>-study beside it)");
}

void draw(const fs::path& dir) {
  const std::string why = run_plot_script("study.py", {dir.string()});
  if (why.empty())
    std::cout << "plots: " << (dir / "plots").string() << '\n';
  else
    std::cout << "no plots: " << why << "; study.csv is complete\n";
}

int study(const Invocation& call) {
  if (call.args.size() != 1) throw usage_error("'adaptsph study' needs one study file");
  const int jobs = call.get<int>("jobs").value_or(1);
  if (jobs < 1) throw usage_error("--jobs must be at least 1");
  study::ReadOptions read;
  if (const auto out = call.get<std::string>("output")) read.output_directory = fs::path(*out);
  read.estimate = !call.has("plot");
  const study::Study s = study::read_study(call.args[0], call.registry, call.loader, read);
  if (call.has("plot")) {
    if (!fs::exists(s.output_directory / "study.csv"))
      throw InputError(SourceLocation{}, "there is no " + (s.output_directory / "study.csv").string() +
                                             " to plot: run 'adaptsph study " + call.args[0] + "' first");
    draw(s.output_directory);
    return ok;
  }
  study::RunOptions run;
  run.jobs = jobs;
  std::error_code ec;
  run.executable = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the adaptsph executable (/proc/self/exe)");
  // In reverse: each --module-path goes in front of those before it.
  const auto& paths = call.loader.search_path();
  for (auto it = paths.rbegin(); it != paths.rend(); ++it) run.module_paths.push_back(it->string());
  run.out = &std::cout;
  run.redraw = ::isatty(STDOUT_FILENO);
  auto records = study::run_cases(s, run);
  const study::Results results = study::evaluate_results(s, std::move(records));
  std::cout << '\n' << study::write_results(s, results, s.output_directory) << '\n';
  std::cout << "results: " << (s.output_directory / "study.csv").string() << ", "
            << (s.output_directory / "references.csv").string() << ", " << (s.output_directory / "study.md").string()
            << '\n';
  draw(s.output_directory);
  return ok;
}

}  // namespace

Command study_command() {
  return {"study",
          "  study FILE [-j N] [--plot]            run a study's cases, measure error against cost: study.csv,\n"
          "                                        study.md, plots (docs/study.md)\n",
          options, study};
}

}  // namespace adaptsph::cli
