// refinement_pattern/*: where a refined particle's children go, with which masses (paper
// Sect. 3.1). One module per pattern; the offsets and mass fractions are the framework's
// (refinement.hpp), computed once per kernel and dimension and cached.
//
// Deck: [Refinement] [Pattern] type = cubical  dispersion = 0.5  smoothing_length_ratio = 0.85 [] []
#include "adaptivity.hpp"

#include <adaptsph/diagnostics.hpp>
#include <adaptsph/refinement.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <utility>

namespace adaptsph::adaptivity {
namespace {

// Children of more than 1.5 h would see far more neighbours than their parent; nothing in the
// paper needs more (its patterns use 0.85 and 0.95).
constexpr double kMaxAlpha = 1.5;

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string short_number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

class Pattern : public RefinementPatternModule {
 public:
  Pattern(const ModuleArgs& a, std::string name)
      : name_(std::move(name)), errors_(a.params), eps_(a.params.real("dispersion")),
        alpha_(a.params.real("smoothing_length_ratio")), centre_(a.params.boolean("centre")),
        optimised_(a.params.string("masses") == "optimised") {
    const auto names = pattern_names(a.dimension);
    if (std::find(names.begin(), names.end(), name_) == names.end())
      throw errors_.block_error("the " + name_ + " pattern does not exist in " + std::to_string(a.dimension) + "D",
                                {"patterns in " + std::to_string(a.dimension) + "D: " + join(names)});
  }

  const SplitPattern& pattern(const KernelModule& kernel, const std::string& kernel_name, int dimension) const override {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto key = std::make_pair(kernel_name, dimension);
    auto it = cache_.find(key);
    if (it != cache_.end()) return it->second;
    return cache_.emplace(key, compute(kernel, kernel_name, dimension)).first->second;
  }

 private:
  std::string label() const { return name_ + (centre_ ? " pattern with centre" : " pattern"); }

  SplitPattern compute(const KernelModule& kernel, const std::string& kernel_name, int dimension) const {
    if (eps_ >= kernel.support())
      throw errors_.param_error("dispersion",
                                short_number(eps_) + " is not below the support of kernel " + kernel_name + " (" +
                                    short_number(kernel.support()) + " h)",
                                {"the children must stay inside the parent's support; the paper uses 0.5 (cubical) and "
                        "2/3 (hexagonal, triangular)"});
    SplitPattern p;
    p.offsets = pattern_offsets(name_, dimension, eps_, centre_);
    p.alpha = alpha_;
    const auto n = p.offsets.size();
    if (optimised_) {
      p.lambda = optimal_mass_fractions(kernel, dimension, p.offsets, alpha_);
      const auto low = std::min_element(p.lambda.begin(), p.lambda.end());
      if (*low <= 0.0) refuse(kernel, kernel_name, dimension, p, static_cast<std::size_t>(low - p.lambda.begin()));
    } else {
      p.lambda.assign(n, 1.0 / static_cast<double>(n));
    }
    p.disturbance = density_disturbance(kernel, dimension, p.offsets, alpha_, p.lambda);
    p.description = label() + ", eps = " + short_number(eps_) + ", alpha = " + short_number(alpha_) + ", " +
                    (optimised_ ? "optimised" : "equal") + " masses";
    return p;
  }

  [[noreturn]] void refuse(const KernelModule& kernel, const std::string& kernel_name, int dimension,
                           const SplitPattern& p, std::size_t child) const {
    double boundary = 0.0;
    const double nearest = nearest_positive_alpha(kernel, dimension, p.offsets, alpha_, 1e-3, kMaxAlpha, &boundary);
    std::vector<std::string> notes;
    if (std::isnan(nearest))
      notes.push_back("no smoothing_length_ratio in (0, " + short_number(kMaxAlpha) +
                      "] gives positive masses at this dispersion");
    else
      notes.push_back("the nearest smoothing_length_ratio with positive masses is " + fixed(nearest, 3) +
                      " (the sign changes at alpha = " + fixed(boundary, 4) + ")");
    notes.push_back("or set masses = equal; `adaptsph pattern-map` maps where the optimised masses are positive");
    throw errors_.param_error("smoothing_length_ratio",
                     "the " + label() + " (kernel " + kernel_name + ", eps = " +
                         short_number(eps_) + ", alpha = " + short_number(alpha_) + ", " + std::to_string(dimension) +
                         "D) gives child " + std::to_string(child) + (centre_ && child == 0 ? " (the centre)" : "") +
                         " the optimised mass fraction lambda = " + short_number(p.lambda[child]) + " <= 0",
                     std::move(notes));
  }

  std::string name_;
  BlockErrors errors_;
  double eps_, alpha_;
  bool centre_, optimised_;
  mutable std::mutex mutex_;
  mutable std::map<std::pair<std::string, int>, SplitPattern> cache_;
};

Schema pattern_schema(const std::string& name, const std::string& doc) {
  Schema s("refinement_pattern", name, doc);
  s.real("dispersion", dim::none,
         "eps, the total dispersion of the pattern in units of the parent's smoothing length h (paper Sect. 3.1); "
         "must be below the kernel's support, checked against the kernel at start-up")
      .above(0);
  s.real("smoothing_length_ratio", dim::none,
         "alpha: every child gets h = alpha h_parent (at most 1.5: larger children would see many more "
         "neighbours than their parent)")
      .above(0)
      .at_most(kMaxAlpha);
  s.boolean("centre", "also put a child at the parent's position (listed first)").optional("false");
  s.choice("masses", {"optimised", "equal"},
           "optimised: the mass fractions that minimise the density disturbance E (eqs. 24-28), refused with an "
           "error if one comes out <= 0; equal: every child gets m_parent / n")
      .optional("optimised");
  return s;
}

}  // namespace

void register_patterns(Registrar& r) {
  struct Entry {
    const char* name;
    const char* doc;
  };
  const Entry entries[] = {
      {"cubical",
       "2D and 3D: 4 (8) children at the corners of a square (cube) of edge eps centred on the parent, edges along "
       "the axes (paper Fig. 3, the default of Table 1: eps = 0.5, alpha = 0.85)"},
      {"triangular", "2D: 3 children at radius eps/2, one vertex on +y (paper Fig. 1)"},
      {"hexagonal", "2D: 6 children at radius eps/2, vertices on +x and -x (paper Fig. 2)"},
      {"tetrahedral",
       "3D: 4 children at radius eps/2 at the corners (1,1,1), (1,-1,-1), (-1,1,-1), (-1,-1,1) of a cube, scaled"},
      {"octahedral", "3D: 6 children at radius eps/2 on the +-x, +-y, +-z axes"},
  };
  for (const Entry& e : entries) {
    const std::string name = e.name;
    r.add(pattern_schema(name, e.doc),
          [name](const ModuleArgs& a) { return std::unique_ptr<Module>(new Pattern(a, name)); });
  }
}

}  // namespace adaptsph::adaptivity
