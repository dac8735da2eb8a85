// adaptsph pattern-map: where a split pattern's optimised masses are positive over (eps, alpha),
// the critical alpha per eps, and a picture of it (paper Fig. 9).
#include "pattern_query.hpp"
#include "plot_script.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

namespace adaptsph::cli {

namespace {

void options(po::options_description& opts) {
  add_pattern_options(opts);
  opts.add_options()("eps-range", po::value<std::string>(), "A:B:N (default 0.02:1:50)")(
      "alpha-range", po::value<std::string>(), "A:B:N (default 0.5:1.5:101)")(
      "output,o", po::value<std::string>(), "MAP.csv; beside it MAP-critical.csv and MAP.png");
}

struct Range {
  double from, to;
  int count;
  double at(int i) const { return count == 1 ? from : from + (to - from) * i / (count - 1); }
};

Range parse_range(const std::string& option, const std::string& text) {
  Range r{};
  char tail = 0;
  if (std::sscanf(text.c_str(), "%lf:%lf:%d%c", &r.from, &r.to, &r.count, &tail) != 3 || r.count < 1 ||
      r.count > 2000 || !(r.from <= r.to))
    throw usage_error("--" + option + " '" + text + "' is not FROM:TO:N with FROM <= TO and 1 <= N <= 2000");
  return r;
}

int pattern_map(const Invocation& call) {
  const auto masses = call.get<std::string>("masses");
  if (masses && *masses != "optimised")
    throw usage_error("'adaptsph pattern-map' maps optimised masses (equal masses are always positive)");
  const auto output = call.get<std::string>("output");
  if (!output || output->empty()) throw usage_error("'adaptsph pattern-map' needs -o MAP.csv");
  PatternQuery q = pattern_query(call);
  const Range eps = parse_range("eps-range", call.get<std::string>("eps-range").value_or("0.02:1:50"));
  const Range alpha = parse_range("alpha-range", call.get<std::string>("alpha-range").value_or("0.5:1.5:101"));
  check_eps(q, eps.from);
  check_eps(q, eps.to);
  if (!(alpha.from > 0.0)) throw usage_error("--alpha-range must start above 0");

  std::vector<double> low(static_cast<std::size_t>(eps.count) * alpha.count);
  const auto start = std::chrono::steady_clock::now();
  // Rows are independent; kernel shapes are pure functions, safe to call from several threads.
#pragma omp parallel for schedule(dynamic)
  for (int i = 0; i < eps.count; ++i) {
    const auto offsets = pattern_offsets(q.pattern, q.dimension, eps.at(i), q.centre);
    for (int j = 0; j < alpha.count; ++j) {
      const auto lambda = optimal_mass_fractions(*q.kernel, q.dimension, offsets, alpha.at(j));
      low[static_cast<std::size_t>(i) * alpha.count + j] = *std::min_element(lambda.begin(), lambda.end());
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::filesystem::path csv = *output;
  std::ofstream out(csv);
  if (!out) throw InputError(SourceLocation{}, "cannot write '" + csv.string() + "'");
  out << "eps,alpha,min_lambda,positive\n" << std::setprecision(12);
  for (int i = 0; i < eps.count; ++i)
    for (int j = 0; j < alpha.count; ++j) {
      const double v = low[static_cast<std::size_t>(i) * alpha.count + j];
      out << eps.at(i) << ',' << alpha.at(j) << ',' << v << ',' << (v > 0.0 ? 1 : 0) << '\n';
    }
  out.close();

  // Per eps, the alpha intervals where every optimised lambda is positive; their ends, refined by
  // bisection between grid points, are the critical alphas (paper Sect. 4.2: about 0.945 for the
  // Gaussian hexagonal and triangular patterns with centre at eps = 2/3).
  std::filesystem::path critical_csv = csv;
  critical_csv.replace_filename(csv.stem().string() + "-critical.csv");
  std::ofstream crit(critical_csv);
  if (!crit) throw InputError(SourceLocation{}, "cannot write '" + critical_csv.string() + "'");
  crit << "eps,alpha_from,alpha_to\n" << std::setprecision(10);
  std::cout << label(q) << ", optimised masses: " << eps.count << " x " << alpha.count << " (eps, alpha) in "
            << std::setprecision(3) << seconds << " s\n";
  std::cout << "alpha where every optimised lambda > 0 (ends refined to 1e-6; '[' or ']' = the end of the range):\n";
  std::cout << std::setw(10) << "eps" << "   alpha\n";
  for (int i = 0; i < eps.count; ++i) {
    const double* row = &low[static_cast<std::size_t>(i) * alpha.count];
    const auto offsets = pattern_offsets(q.pattern, q.dimension, eps.at(i), q.centre);
    auto edge = [&](int j) {  // the sign change between grid points j and j + 1
      return positive_mass_boundary(*q.kernel, q.dimension, offsets, alpha.at(j), alpha.at(j + 1), 1e-6);
    };
    std::ostringstream line;
    line << std::fixed << std::setprecision(5);
    int runs = 0;
    for (int j = 0; j < alpha.count; ++j) {
      if (!(row[j] > 0.0) || (j > 0 && row[j - 1] > 0.0)) continue;
      int last = j;
      while (last + 1 < alpha.count && row[last + 1] > 0.0) ++last;
      const double from = j == 0 ? alpha.from : edge(j - 1), to = last == alpha.count - 1 ? alpha.to : edge(last);
      crit << eps.at(i) << ',';  // an end of the range is no boundary: left empty
      if (j > 0) crit << from;
      crit << ',';
      if (last < alpha.count - 1) crit << to;
      crit << '\n';
      line << (runs++ ? ", " : "") << (j == 0 ? "[" : "(") << from << ", " << to
           << (last == alpha.count - 1 ? "]" : ")");
    }
    std::cout << std::setw(10) << std::setprecision(5) << eps.at(i) << "   " << (runs ? line.str() : "none") << '\n';
  }
  crit.close();
  std::cout << "wrote " << csv.string() << " and " << critical_csv.string() << '\n';

  std::filesystem::path png = csv;
  png.replace_extension(".png");
  const std::string why =
      run_plot_script("pattern_map.py", {csv.string(), critical_csv.string(), png.string(), label(q) + ", optimised masses"});
  if (why.empty())
    std::cout << "wrote " << png.string() << '\n';
  else
    std::cout << "no picture: " << why << "; the CSV files are complete\n";
  return ok;
}

}  // namespace

Command pattern_map_command() {
  return {"pattern-map",
          "  pattern-map --kernel K --pattern P [--centre] [--dimension 2|3] [--eps-range A:B:N]\n"
          "          [--alpha-range A:B:N] -o MAP.csv\n"
          "                                        where the optimised masses are positive over (eps, alpha):\n"
          "                                        MAP.csv, the critical alpha per eps (MAP-critical.csv)\n"
          "                                        and a picture MAP.png (paper Fig. 9)\n",
          options, pattern_map};
}

}  // namespace adaptsph::cli
