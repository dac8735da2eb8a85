#include "sph_scheme.hpp"

#include "pair_sums.hpp"

#include <adaptsph/state.hpp>

#include <adaptsph/dimension.hpp>
#include <adaptsph/groups.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

namespace adaptsph {

const Schema& sph_schema() {
  static const Schema s = [] {
    Schema s("framework", "SPH", "Options of the SPH scheme for continua; each is off unless set.");
    s.real("cfl", dim::none,
           "time step factor: dt = cfl * min(h / (c + |v| + 0.6 (alpha c + beta max_j mu_ij)), h / (4.5 zeta c), "
           "sqrt(h / |a|)), alpha, beta the artificial viscosity, zeta the hourglass control")
        .optional("0.3")
        .above(0)
        .at_most(1);
    s.real("viscosity_alpha", dim::none,
           "Monaghan artificial viscosity, linear term (recommended 1 for impacts, 0.1-0.5 for quasi-static)")
        .optional("0")
        .at_least(0);
    s.real("viscosity_beta", dim::none, "Monaghan artificial viscosity, quadratic term (recommended 2 alpha)")
        .optional("0")
        .at_least(0);
    s.real("artificial_stress", dim::none,
           "Gray-Monaghan artificial stress factor epsilon against tensile instability (recommended 0.3)")
        .optional("0")
        .at_least(0)
        .at_most(1);
    s.real("artificial_stress_exponent", dim::none, "exponent n of the artificial stress (recommended 4)")
        .optional("4")
        .above(0);
    s.boolean("gradient_correction",
              "correct the velocity gradient so it is exact for linear velocity fields (Bonet & Lok 1999): no "
              "spurious stress from rigid rotation or at free surfaces")
        .optional("true");
    s.boolean("momentum_correction",
              "with gradient_correction, use the same corrected kernel gradient in the momentum equation, so that "
              "the pair forces do exactly the work sigma : L and energy is conserved (recommended for elastic "
              "vibration and bending: without it the corrected gradient feeds energy in)")
        .optional("false");
    s.choice("momentum_form", {"density_weighted", "paper"},
             "the pair term of the momentum equation: density_weighted (sigma_i + sigma_j) / (rho_i rho_j), whose "
             "work is exactly the stress power of the velocity gradient (sum_j V_j ...), so energy is kept across "
             "density contrasts; paper: eq. 3's sigma_i / rho_i^2 + sigma_j / rho_j^2, which across a contrast of "
             "1:2 already gains 10 % energy (docs/stability.md); both conserve momentum")
        .optional("density_weighted");
    s.real("hourglass_control", dim::none,
           "hourglass control factor zeta: a viscosity zeta rho c h on the part of each pair's velocity difference "
           "that the velocity gradients do not explain, against zero-energy modes (recommended 0.3 for elastic "
           "vibration and bending, with gradient_correction)")
        .optional("0")
        .at_least(0);
    s.real("neighbour_skin", dim::none, "extra neighbour search radius, as a fraction of the largest support")
        .optional("0.1")
        .at_least(0)
        .at_most(1);
    s.boolean("neighbour_patch",
              "where refinement or coarsening replaced a few particles, patch the neighbour list "
              "for the new ones instead of rebuilding it (the same sums; false: always rebuild)")
        .optional("true");
    s.integer("reorder_every",
              "store the particles in cell order (neighbours close in memory, a faster neighbour search) at the "
              "start and every this many steps; refinement and coarsening also do it whenever they change the "
              "particles; 0: only they do")
        .optional("1000")
        .at_least(0);
    return s;
  }();
  return s;
}

namespace {

// The stress power per unit volume sigma : L, sigma = -p I + S (S null: no deviatoric stress), of one
// particle: its p, its S and its L (D x D, row-major).
template <int D>
double stress_power(double pressure, const double* S, const double* L) {
  double power = 0.0;
  for (int a = 0; a < D; ++a) {
    power -= pressure * L[a * D + a];
    if (S)
      for (int b = 0; b < D; ++b) power += S[a * D + b] * L[a * D + b];
  }
  return power;
}

class NeighbourSearch : public Module {
 public:
  explicit NeighbourSearch(long long reorder_every) : reorder_every_(reorder_every) {}

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::neighbour_search);
    x_ = d.reads<Vector>("position");
    h_ = d.reads<Scalar>("h");
  }
  void run(Stage, Simulation& sim) override {
    // On the step number alone (step 0 is the start): a restarted run reorders where the original did.
    // Once per step number: the start's forces and the first step's both run at step 0, and a
    // second reordering there, after the first drift, rebuilt the whole list at the start whenever a
    // particle of the lattice had crossed a cell boundary (the 10^6-particle 3D scene).
    if (reorder_every_ > 0 && sim.step % reorder_every_ == 0 && sim.step != reordered_at_) {
      store_in_cell_order(sim.particles, sim.neighbours);
      reordered_at_ = sim.step;
    }
    sim.neighbours.update(sim.particles);
    if (!checked_) check_counts(sim, x_.in(sim.particles), h_.in(sim.particles));
    checked_ = true;
  }

 private:
  // A smoothing length too small for the spacing leaves the SPH sums with almost no terms; that is
  // a deck mistake, reported before the first step.
  static void check_counts(const Simulation& sim, const double* x, const double* h) {
    const Particles& p = sim.particles;
    const int D = p.dimension();
    const double support = sim.kernel()->support();
    std::vector<std::size_t> counts(p.size(), 0);
    for (std::size_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j : sim.neighbours.of(i)) {
        const double r2 = squared_distance(x + i * D, x + j * D, D);
        if (r2 < std::pow(support * 0.5 * (h[i] + h[j]), 2)) ++counts[i];
      }
    if (counts.empty()) return;
    std::nth_element(counts.begin(), counts.begin() + counts.size() / 2, counts.end());
    const std::size_t median = counts[counts.size() / 2], needed = D == 2 ? 8 : 20;
    if (median < needed)
      throw InputError(SourceLocation{}, "the smoothing length is too small for the particle spacing, or the bodies "
                                         "too small for it: half the particles have " +
                                         (median == 0 ? std::string("no neighbour") : "only " + std::to_string(median) + " neighbours") +
                                         " inside the kernel support (at least " + std::to_string(needed) +
                                         " are needed in " + std::to_string(D) + "D)",
                       {"increase 'smoothing_length_factor' of the geometry (1.2 to 1.5 is usual); a body needs a few "
                        "particles across"});
  }
  long long reorder_every_;
  bool checked_ = false;
  long long reordered_at_ = -1;  // the step number of the last reordering
  FieldReader<Vector> x_;
  FieldReader<Scalar> h_;
};

// ---- continuity (eq. 4) and velocity gradient ----

// A few doubles as one value (GCC's vector extension), as wide as the target's registers: four
// with AVX, two (SSE2) in a generic x86-64 build, where a four-wide value goes through memory. Each
// lane is computed as the scalar code would, so the sums do not depend on the width. Aligned to a
// double only: the records it is loaded from start at any double.
#ifdef __AVX__
constexpr int kLanes = 4;
#else
constexpr int kLanes = 2;
#endif
using Lanes = double __attribute__((vector_size(kLanes * sizeof(double)), aligned(alignof(double))));
[[gnu::always_inline]] inline Lanes load_lanes(const double* p) {
  Lanes v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
[[gnu::always_inline]] inline void store_lanes(double* p, Lanes v) { __builtin_memcpy(p, &v, sizeof v); }
template <std::size_t... I>
[[gnu::always_inline]] inline Lanes pick_lanes(const double* from, const int* index, std::index_sequence<I...>) {
  return Lanes{from[index[I]]...};
}

// The corrected continuity's pair terms, the velocity gradient's dv_a dx_b by rows, then the upper
// triangle of M's -dx_a dx_b (sum V_j (x_j - x_i) (x) grad W), then a zero: 16 numbers in 3D, 8 in
// 2D, each the product of two of dv, dx, -dx and 0, computed a Lanes at a time (the compiler did
// not combine the scalar loop's stores into the neighbour's record).
template <int D>
constexpr int kPairTermWidth = D == 2 ? 8 : 16;
template <int D>
constexpr int kPairTermLanes = kPairTermWidth<D> / kLanes;
template <int D>
[[gnu::always_inline]] inline void corrected_pair_terms(const double* dx, const double* dv, Lanes* terms) {
  constexpr int kZero = 3 * D;
  // 3D: L = dv (x) dx by rows (9), then M's -dx_a dx_b for a <= b (6), then 0.
  constexpr int left3[16] = {0, 0, 0, 1, 1, 1, 2, 2, 2, 6, 6, 6, 7, 7, 8, kZero};
  constexpr int right3[16] = {3, 4, 5, 3, 4, 5, 3, 4, 5, 3, 4, 5, 4, 5, 5, kZero};
  // 2D: L (4), M's upper triangle (3), 0.
  constexpr int left2[8] = {0, 0, 1, 1, 4, 4, 5, kZero};
  constexpr int right2[8] = {2, 3, 2, 3, 2, 3, 3, kZero};
  const int* left = D == 2 ? left2 : left3;
  const int* right = D == 2 ? right2 : right3;
  double from[3 * D + 1];
  for (int a = 0; a < D; ++a) {
    from[a] = dv[a];
    from[D + a] = dx[a];
    from[2 * D + a] = -dx[a];
  }
  from[kZero] = 0.0;
  for (int k = 0; k < kPairTermLanes<D>; ++k)
    terms[k] = pick_lanes(from, left + k * kLanes, std::make_index_sequence<kLanes>{}) *
               pick_lanes(from, right + k * kLanes, std::make_index_sequence<kLanes>{});
}

class Continuity : public Module {
 public:
  // `share` keeps each particle's correction C_i = M_i^-T in the kernel_correction field, for the
  // momentum equation to use the very same corrected gradient (momentum_correction).
  Continuity(std::vector<MaterialGroups> m, bool correct, bool share, bool deviatoric, std::shared_ptr<PairSums> sums)
      : materials_(std::move(m)), correct_(correct), share_(correct && share), deviatoric_(deviatoric), sums_(std::move(sums)) {}

  void declare(ModuleDeclaration& d) override {
    d.uses_neighbours();
    if (share_)
      d.defines({"kernel_correction", FieldKind::tensor,
                 "Bonet-Lok correction M^-T of the kernel gradient (identity where M is near-singular)"});
    d.runs_at(Stage::density);
    x_ = d.reads<Vector>("position");
    v_ = d.reads<Vector>("velocity");
    m_ = d.reads<Scalar>("mass");
    h_ = d.reads<Scalar>("h");
    rho_ = d.updates<Scalar>("density");
    rate_ = d.writes<Scalar>("density_rate");
    grad_ = d.writes<Tensor>("velocity_gradient");
    if (share_) correction_ = d.writes<Tensor>("kernel_correction");
    pressure_ = d.reads<Scalar>("pressure");
    if (deviatoric_) S_ = d.reads<Tensor>("stress");
    energy_ = d.updates<Scalar>("internal_energy");
  }

  void setup(Simulation& sim) override {
    // Every particle needs exactly one material: its density and stress evolve by its laws.
    const Particles& p = sim.particles;
    std::vector<int> owners(p.group_names().size(), 0);
    for (const auto& m : materials_) {
      if (m.groups.empty()) {
        for (auto& o : owners) ++o;
        continue;
      }
      for (const auto& g : m.groups) {
        int k = p.find_group(g);
        if (k < 0)
          throw InputError(SourceLocation{}, "[Materials/" + m.name + "] 'groups': there is no particle group '" + g + "'",
                           {suggestion_note(g, p.group_names(), "groups")});
        ++owners[k];
      }
    }
    for (std::size_t g = 0; g < owners.size(); ++g) {
      if (owners[g] == 0)
        throw InputError(SourceLocation{}, "particle group '" + p.group_names()[g] + "' has no material",
                         {"list it in the 'groups' of a [Materials/<name>] block"});
      if (owners[g] > 1)
        throw InputError(SourceLocation{}, "particle group '" + p.group_names()[g] + "' belongs to several materials",
                         {"each group may appear in the 'groups' of one material only"});
    }
  }

  void run(Stage, Simulation& sim) override {
    with_dimension(sim.dimension(), [&]<int D>() {
      if (correct_)
        compute<D, true>(sim);
      else
        compute<D, false>(sim);
    });
  }

 private:
  // kCorrect: gradient_correction, which needs M and takes the density rate from the corrected L.
  template <int D, bool kCorrect>
  void compute(Simulation& sim) {
    Particles& p = sim.particles;
    const Kernel& kernel = *sim.kernel();
    const NeighbourList& nl = sim.neighbours;
    const std::size_t n = p.size();
    const double* x = x_.in(p);
    const double* v = v_.in(p);
    const double* m = m_.in(p);
    const double* h = h_.in(p);
    double* rho = rho_.in(p);
    double* rate = rate_.in(p);
    double* grad = grad_.in(p);
    double* correction = share_ ? correction_.in(p) : nullptr;
    volume_.resize(n);  // V_j = m_j / rho_j once per particle, not once per pair
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t j = 0; j < n; ++j) volume_[j] = m[j] / rho[j];
    // Each pair once: L and M (corrected) or drho and L (uncorrected) of both particles from the same
    // dx, dv and kernel gradient (for j, dx and dv change sign together). Record: drho (uncorrected),
    // L (D x D), M (corrected, upper triangle). The corrected density rate is -rho tr(L M^-1); eq. 4's
    // drho is summed only where M cannot be inverted.
    // Corrected, the record is padded to whole Lanes (3D: 9 + 6 = 15 of 16, 2D: 4 + 3 = 7 of 8).
    constexpr int kL = kCorrect ? 0 : 1, kM = kL + D * D;
    constexpr int kWidth = kCorrect ? kPairTermWidth<D> : kM;
    const auto gradient = kernel.pair_gradient<D>();
    const double* vol = volume_.data();
    sums_->run(nl, n, kWidth, [&](std::size_t i, auto target) {
      // Particle i's numbers in locals: the stores below go through double*, which could alias them.
      double xi[D], vi[D];
      for (int a = 0; a < D; ++a) {
        xi[a] = x[i * D + a];
        vi[a] = v[i * D + a];
      }
      const double vol_i = vol[i];
      if constexpr (kCorrect) {
        Lanes own[kPairTermLanes<D>] = {};
        for_each_pair<D>(nl.upper(i), x, h, xi, h[i], gradient, [&](std::uint32_t j, double F, const double* dx, double) {
          double dv[D];
          for (int a = 0; a < D; ++a) dv[a] = v[j * D + a] - vi[a];
          Lanes terms[kPairTermLanes<D>];
          corrected_pair_terms<D>(dx, dv, terms);
          const double wj = vol[j] * F, wi = vol_i * F;
          double* other = target(j);
          for (int k = 0; k < kPairTermLanes<D>; ++k) {
            own[k] += wj * terms[k];
            store_lanes(other + k * kLanes, load_lanes(other + k * kLanes) + wi * terms[k]);
          }
        });
        double* mine = target(i);
        for (int k = 0; k < kPairTermLanes<D>; ++k) store_lanes(mine + k * kLanes, load_lanes(mine + k * kLanes) + own[k]);
      } else {
        const double mi = m[i];
        double own[kWidth] = {};
        for_each_pair<D>(nl.upper(i), x, h, xi, h[i], gradient, [&](std::uint32_t j, double F, const double* dx, double) {
          double* other = target(j);
          double dv[D];
          for (int a = 0; a < D; ++a) dv[a] = v[j * D + a] - vi[a];
          double s = 0.0;
          for (int a = 0; a < D; ++a) s += dv[a] * dx[a];
          s *= F;
          own[0] -= m[j] * s;  // m_j (v_i - v_j) . grad_i W, eq. 4
          other[0] -= mi * s;
          const double wj = vol[j] * F, wi = vol_i * F;
          for (int a = 0; a < D; ++a)
            for (int b = 0; b < D; ++b) {
              const double p = dv[a] * dx[b];
              own[kL + a * D + b] += wj * p;
              other[kL + a * D + b] += wi * p;
            }
        });
        double* mine = target(i);
        for (int k = 0; k < kWidth; ++k) mine[k] += own[k];
      }
    }, [](double* into, const double* from) {
      for (int k = 0; k < kWidth; ++k) into[k] += from[k];
    });
#pragma omp parallel for schedule(static) if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      const double* record = sums_->record(i);
      Eigen::Map<Eigen::Matrix<double, D, D, Eigen::RowMajor>> Li(grad + i * D * D);
      Li = Eigen::Map<const Eigen::Matrix<double, D, D, Eigen::RowMajor>>(record + kL);
      if constexpr (!kCorrect) {
        rate[i] = record[0];
        continue;
      }
      Eigen::Matrix<double, D, D> M;
      for (int a = 0, k = kM; a < D; ++a)
        for (int b = a; b < D; ++b, ++k) M(a, b) = M(b, a) = record[k];
      // Bonet-Lok: L M^-1 is exact for linear velocity fields; skip an ill-conditioned M (too few
      // neighbours, or a crushed neighbourhood in an impact): det M below a tenth of (|M| / sqrt D)^D,
      // an eigenvalue ratio of about 20. Where M^-1 is larger the correction feeds energy in
      // (docs/stability.md: 1e-3 let a 1 km/s rod impact double its energy, or blow up).
      const double scale = M.norm() / std::sqrt(double(D));  // an eigenvalue's size
      const bool invertible = std::fabs(M.determinant()) > 0.1 * (D == 2 ? scale * scale : scale * scale * scale);
      Eigen::Matrix<double, D, D> Minv = Eigen::Matrix<double, D, D>::Identity();
      if (invertible) {
        Minv = M.inverse();
        Li = (Li * Minv).eval();
        rate[i] = -rho[i] * Li.trace();  // eq. 2 with the corrected divergence
      } else {
        rate[i] = density_rate<D>(i, nl.of(i), x, v, m, h, gradient);  // eq. 4
      }
      if (correction)
        Eigen::Map<Eigen::Matrix<double, D, D, Eigen::RowMajor>>(correction + i * D * D) = Minv.transpose();
    }
    // The stress power of the step is the trapezoid of the stress at its start and at its end on
    // this step's L, as the kinetic energy's change is the mean of the two kicks' work: the start's
    // half is added here, before the EOS and strength replace the stress, the end's by the momentum
    // equation. (All of it at the end's stress is first order: an elastic body gains energy.)
    const double dt = sim.dt;
    const double* pr = pressure_.in(p);
    const double* S = deviatoric_ ? S_.in(p) : nullptr;
    double* energy = energy_.in(p);
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i)
      energy[i] += 0.5 * dt * stress_power<D>(pr[i], S ? S + i * D * D : nullptr, grad + i * D * D) / rho[i];
    // Density is advanced after all rates are known: the gradient above used the old densities.
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) rho[i] += dt * rate[i];
  }

  // Eq. 4 for particle i alone, sum_j m_j (v_i - v_j) . grad_i W over all its neighbours.
  template <int D>
  static double density_rate(std::size_t i, std::span<const std::uint32_t> neighbours, const double* x, const double* v,
                             const double* m, const double* h, const Kernel::PairGradient<D>& gradient) {
    double drho = 0.0;
    for_each_pair<D>(neighbours, x, h, x + i * D, h[i], gradient, [&](std::uint32_t j, double F, const double* dx, double) {
      double s = 0.0;
      for (int a = 0; a < D; ++a) s += (v[j * D + a] - v[i * D + a]) * dx[a];
      drho -= m[j] * F * s;
    });
    return drho;
  }

  std::vector<MaterialGroups> materials_;
  bool correct_, share_, deviatoric_;
  std::vector<double> volume_;
  std::shared_ptr<PairSums> sums_;
  FieldReader<Vector> x_, v_;
  FieldReader<Scalar> m_, h_, pressure_;
  FieldReader<Tensor> S_;
  FieldWriter<Scalar> rho_, rate_, energy_;
  FieldWriter<Tensor> grad_, correction_;
};

// ---- momentum (eq. 3) ----

class Momentum : public Module {
 public:
  Momentum(const Params& sph, bool deviatoric, std::shared_ptr<PairSums> sums)
      : cfl_(sph.real("cfl")),
        alpha_(sph.real("viscosity_alpha")),
        beta_(sph.real("viscosity_beta")),
        eps_(sph.real("artificial_stress")),
        n_(sph.real("artificial_stress_exponent")),
        hourglass_(sph.real("hourglass_control")),
        weighted_(sph.string("momentum_form") == "density_weighted"),
        form_where_(sph.where("momentum_form")),
        correct_(sph.boolean("gradient_correction") && sph.boolean("momentum_correction")),
        deviatoric_(deviatoric),
        sums_(std::move(sums)) {}

  // Eq. 3's pair term does not do the stress power's work where the density jumps: refused for a
  // contrast above 1:3 (measured, docs/stability.md: +10 % energy at 1:2, +23 % at 1:3, +38 % at 1:5,
  // a blow-up at 1:10, 310 E0 at 1:100; the bound was set after seeing these).
  void setup(Simulation& sim) override {
    if (weighted_ || sim.particles.size() == 0) return;
    const FieldArray& rho = sim.particles.field("density");
    const auto [lo, hi] = std::minmax_element(rho.data.begin(), rho.data.end());
    if (*hi > 3.0 * *lo) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "densities from %.4g to %.4g kg/m^3 (1:%.3g)", *lo, *hi, *hi / *lo);
      throw InputError(form_where_, std::string("[SPH] momentum_form = paper with ") + buf +
                                        ": eq. 3's pair term gains energy across a density contrast (+23 % at 1:3, "
                                        "a blow-up at 1:10; docs/stability.md)",
                       {"use momentum_form = density_weighted (the default), or densities within 1:3"});
    }
  }

  void declare(ModuleDeclaration& d) override {
    d.uses_neighbours();
    d.runs_at(Stage::acceleration);
    x_ = d.reads<Vector>("position");
    v_ = d.reads<Vector>("velocity");
    m_ = d.reads<Scalar>("mass");
    h_ = d.reads<Scalar>("h");
    rho_ = d.reads<Scalar>("density");
    pressure_ = d.reads<Scalar>("pressure");
    sound_speed_ = d.reads<Scalar>("sound_speed");
    L_ = d.reads<Tensor>("velocity_gradient");
    if (deviatoric_) S_ = d.reads<Tensor>("stress");
    if (correct_) correction_ = d.reads<Tensor>("kernel_correction");
    acc_ = d.writes<Vector>("acceleration");
    energy_ = d.writes<Scalar>("internal_energy");
  }

  void run(Stage, Simulation& sim) override {
    with_dimension(sim.dimension(), [&]<int D>() { compute<D>(sim); });
  }

  // The viscosity's largest mu per particle from the last force evaluation, which the next time
  // step uses.
  void save_state(StateWriter& w, const Simulation& sim) const override {
    w.write("mu_max", std::span<const double>(mu_max_));
    w.write("mu_current", static_cast<std::int64_t>(mu_revision_ == sim.particles.revision()));
  }
  void restore_state(const StateReader& r, Simulation& sim) override {
    mu_max_ = r.reals("mu_max");
    mu_revision_ = r.integer("mu_current") ? sim.particles.revision() : 0;
  }

  // CFL on a signal speed, a diffusive limit and an acceleration criterion, from the state of the last
  // step. The artificial viscosity adds kVisc (alpha c + beta max_j |mu_ij|) to c + |v| (Monaghan 1992,
  // Sect. 10). The hourglass viscosity nu = zeta c h acts on the zero-energy modes, which have almost
  // no stiffness, so it is a limit of its own, dt <= h^2 / (kHourglass nu) (as for physical viscosity,
  // Morris et al. 1997). The coefficients are measured (docs/solid-mechanics.md, the time step).
  double stable_time_step(const Simulation& sim) const override {
    const Particles& p = sim.particles;
    const int D = p.dimension();
    const double* v = v_.in(p);
    const double* a = acc_.in(p);
    const double* h = h_.in(p);
    const double* c = sound_speed_.in(p);
    const std::size_t n = p.size();
    // mu from the last force evaluation; if refinement or merging changed the particles since, the
    // largest of all stands for each.
    const bool same = mu_revision_ == p.revision();
    const double mu_all = mu_max_.empty() ? 0.0 : *std::max_element(mu_max_.begin(), mu_max_.end());
    const double cfl = cfl_, alpha = alpha_, beta = beta_, hourglass = hourglass_;
    const double* mu_max = mu_max_.data();
    double dt = std::numeric_limits<double>::infinity();
#pragma omp parallel for reduction(min : dt) if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      double v2 = 0, a2 = 0;
      for (int k = 0; k < D; ++k) {
        v2 += v[i * D + k] * v[i * D + k];
        a2 += a[i * D + k] * a[i * D + k];
      }
      const double mu = beta > 0 ? (same ? mu_max[i] : mu_all) : 0.0;
      const double speed = c[i] + std::sqrt(v2) + kVisc * (alpha * c[i] + beta * mu);
      const double diffusion = kHourglass * hourglass * c[i];
      // Without a jump, so that the loop is vectorised: a zero speed, diffusion or acceleration
      // gives h / 0 = infinity, which the minimum passes over.
      dt = std::min(dt, cfl * h[i] / speed);
      dt = std::min(dt, cfl * h[i] / diffusion);
      dt = std::min(dt, cfl * std::sqrt(h[i] / std::sqrt(a2)));
    }
    return dt;
  }

 private:
  // Longer than the framework's other functions on purpose: the pair loop computes each pair's
  // distance, kernel gradient and viscosity once and uses them in every term (stress, artificial
  // stress, viscosity, hourglass control, heating); split by term, it would walk the pairs once
  // per term.
  template <int D>
  void compute(Simulation& sim) {
    Particles& p = sim.particles;
    const Kernel& kernel = *sim.kernel();
    const NeighbourList& nl = sim.neighbours;
    const std::size_t n = p.size();
    const double* x = x_.in(p);
    const double* v = v_.in(p);
    const double* m = m_.in(p);
    const double* h = h_.in(p);
    const double* rho = rho_.in(p);
    const double* pr = pressure_.in(p);
    const double* c = sound_speed_.in(p);
    const double* S = deviatoric_ ? S_.in(p) : nullptr;
    double* acc = acc_.in(p);
    const double* L = L_.in(p);
    double* energy = energy_.in(p);
    const double dt = sim.dt;

    // sigma_i w_i and the artificial stress R_i w_i per particle, once: w_i = 1 for the density-weighted
    // pair term (sigma_i + sigma_j) / (rho_i rho_j), 1 / rho_i^2 for eq. 3's.
    sigma_.resize(n * D * D);  // every entry is written below
    // momentum_correction: the same corrected kernel gradient C_i grad W, C_i = M_i^-T, as the velocity
    // gradient (continuity computed it); then the work of the pair forces is exactly sigma : L and
    // energy is conserved. Correcting L alone feeds energy in (blow-ups near free surfaces in bending).
    const double* correction = correct_ ? correction_.in(p) : nullptr;
    artificial_.resize(eps_ > 0 ? n * D * D : 0);
    spacing_.assign(eps_ > 0 ? n : 0, 0.0);
    mu_max_.assign(beta_ > 0 ? n : 0, 0.0);  // max_j |mu_ij| of each particle, for the time step
    if (beta_ > 0) mu_revision_ = p.revision();
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      Eigen::Matrix<double, D, D> s = Eigen::Matrix<double, D, D>::Identity() * -pr[i];  // eq. 5
      if (S)
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) s(a, b) += S[i * D * D + a * D + b];
      const double inv_rho2 = weighted_ ? 1.0 : 1.0 / (rho[i] * rho[i]);
      const double power = stress_power<D>(pr[i], S ? S + i * D * D : nullptr, L + i * D * D);
      // Stored by columns: the pair loop sums t = sum_b column_b dx_b, a vector operation over the rows.
      Eigen::Map<Eigen::Matrix<double, D, D, Eigen::ColMajor>> sig(sigma_.data() + i * D * D);
      if (correct_)
        sig = s * Eigen::Map<const Eigen::Matrix<double, D, D, Eigen::RowMajor>>(correction + i * D * D) * inv_rho2;
      else
        sig = s * inv_rho2;
      energy[i] += 0.5 * dt * power / rho[i];  // the end's half of the trapezoid (Continuity adds the start's)
      if (eps_ > 0) {
        spacing_[i] = std::pow(m[i] / rho[i], 1.0 / D);  // the particle spacing dp of f = W(r) / W(dp)
        // Gray, Monaghan & Swift (2001): repulsion against tensile principal stresses only.
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> es(s);
        Eigen::Matrix<double, D, 1> r = es.eigenvalues();
        for (int k = 0; k < D; ++k) r(k) = r(k) > 0 ? -eps_ * r(k) * inv_rho2 : 0.0;
        Eigen::Matrix<double, D, D> R = es.eigenvectors() * r.asDiagonal() * es.eigenvectors().transpose();
        for (int a = 0; a < D; ++a)
          for (int b = 0; b < D; ++b) artificial_[i * D * D + a * D + b] = R(a, b);
      }
    }

    // Each pair once, added to both particles: the pair force is antisymmetric (dx changes sign,
    // the bracket of eq. 3 does not), the heating and the largest |mu| symmetric. Record:
    // acceleration (D), heating, max |mu|.
    constexpr int kHeat = D, kMu = D + 1, kWidth = D + 2;
    const auto gradient = kernel.pair_gradient<D>();
    const double* sigma = sigma_.data();
    const double alpha = alpha_, beta = beta_;
    const bool viscous = alpha > 0 || beta > 0;
    const double eps = eps_, exponent = n_, hourglass = hourglass_;
    const double* artificial = artificial_.data();
    const double* spacing = spacing_.data();
    // The terms a deck switches off are compiled out of the pair loop.
    auto pairs = [&](auto viscous_on, auto stress_on, auto hourglass_on, auto weighted_on) {
      constexpr bool kViscous = decltype(viscous_on)::value, kStress = decltype(stress_on)::value;
      constexpr bool kHourglass = decltype(hourglass_on)::value, kWeighted = decltype(weighted_on)::value;
      sums_->run(nl, n, kWidth, [&](std::size_t i, auto target) {
        double own[kWidth] = {};
        // Particle i's numbers in locals: the stores below go through double*, which could alias them.
        double xi[D], vi[D], sigma_i[D * D];
        for (int a = 0; a < D; ++a) {
          xi[a] = x[i * D + a];
          vi[a] = v[i * D + a];
        }
        for (int k = 0; k < D * D; ++k) sigma_i[k] = sigma[i * D * D + k];
        const double mi = m[i], hi = h[i], ci = c[i], rhoi = rho[i], inverse_hi = 1.0 / hi;
        const double* Li = L + i * D * D;
        for (std::uint32_t j : nl.upper(i)) {
          double dx[D], dv[D], r2 = 0.0, vdotx = 0.0;
          for (int a = 0; a < D; ++a) {
            dx[a] = xi[a] - x[j * D + a];
            dv[a] = vi[a] - v[j * D + a];
            r2 += dx[a] * dx[a];
            vdotx += dv[a] * dx[a];
          }
          const double hj = h[j], hij = 0.5 * (hi + hj);
          const double F = hj == hi ? gradient(r2, hi, inverse_hi) : gradient(r2, hij);
          if (F == 0.0) continue;
          double* other = target(j);
          // Monaghan artificial viscosity, only for approaching pairs. The heat the viscous pair
          // forces make is the pair's dissipated work, half to each particle, so that kinetic +
          // internal energy is kept (Monaghan 1992, eq. 4.3).
          double visc = 0.0;
          if (kViscous && vdotx < 0) {
            const double mu = hij * vdotx / (r2 + 0.01 * hij * hij);
            own[kMu] = std::max(own[kMu], -mu);
            other[kMu] = std::max(other[kMu], -mu);
            visc = (-alpha * 0.5 * (ci + c[j]) * mu + beta * mu * mu) / (0.5 * (rhoi + rho[j]));
            const double heat = 0.5 * visc * F * vdotx;
            own[kHeat] += m[j] * heat;
            other[kHeat] += mi * heat;
          }
          double fn = 0.0;
          if constexpr (kStress) {
            const double f = kernel.value(std::sqrt(r2), hij) / kernel.value(0.5 * (spacing[i] + spacing[j]), hij);
            fn = exponent == 4.0 ? (f * f) * (f * f) : std::pow(f, exponent);
          }
          if constexpr (kHourglass) {
            // Viscosity mu = zeta rho c h on e_ij = (v_j - v_i) - (L_i + L_j)/2 (x_j - x_i), the part of the pair's
            // velocity difference that no linear field explains: the zero-energy modes, which L cannot see.
            const double mu = hourglass * 0.5 * (rhoi + rho[j]) * 0.5 * (ci + c[j]) * hij;
            const double scale = 2.0 * mu / (rhoi * rho[j]) * F;
            for (int a = 0; a < D; ++a) {
              double e = -dv[a];
              for (int b = 0; b < D; ++b) e += 0.5 * (Li[a * D + b] + L[j * D * D + a * D + b]) * dx[b];
              const double g = scale * e;
              own[a] -= m[j] * g;
              other[a] += mi * g;
              own[kHeat] += 0.5 * m[j] * g * dv[a];
              other[kHeat] += 0.5 * mi * g * dv[a];
            }
          }
          const double* sigma_j = sigma + j * D * D;
          const double mjF = m[j] * F, miF = mi * F;
          const double g = kWeighted ? 1.0 / (rhoi * rho[j]) : 1.0;  // the stress terms' pair weight
          double t[D] = {};
          for (int b = 0; b < D; ++b)
            for (int a = 0; a < D; ++a) {
              double T = sigma_i[b * D + a] + sigma_j[b * D + a];  // eq. 3, sigma by columns
              if constexpr (kStress) T += fn * (artificial[i * D * D + a * D + b] + artificial[j * D * D + a * D + b]);
              t[a] += T * dx[b];
            }
          for (int a = 0; a < D; ++a) {
            t[a] = g * t[a] - visc * dx[a];
            own[a] += mjF * t[a];
            other[a] -= miF * t[a];
          }
        }
        double* mine = target(i);
        for (int a = 0; a <= kHeat; ++a) mine[a] += own[a];
        mine[kMu] = std::max(mine[kMu], own[kMu]);
      }, [&](double* into, const double* from) {
        for (int a = 0; a <= kHeat; ++a) into[a] += from[a];
        into[kMu] = std::max(into[kMu], from[kMu]);
      });
    };
    auto with = [](bool on, auto&& next) { on ? next(std::true_type{}) : next(std::false_type{}); };
    with(viscous, [&](auto V) {
      with(eps > 0, [&](auto S) { with(hourglass > 0, [&](auto H) { with(weighted_, [&](auto W) { pairs(V, S, H, W); }); }); });
    });
#pragma omp parallel for if (n >= kMinParallelLoop)
    for (std::size_t i = 0; i < n; ++i) {
      const double* record = sums_->record(i);
      for (int a = 0; a < D; ++a) acc[i * D + a] += record[a];
      energy[i] += dt * record[kHeat];
      if (beta_ > 0) mu_max_[i] = record[kMu];
    }
  }

  // Time step coefficients of the artificial viscosity and of the hourglass control (stable_time_step).
  static constexpr double kVisc = 0.6, kHourglass = 4.5;

  double cfl_, alpha_, beta_, eps_, n_;
  double hourglass_;
  bool weighted_;  // momentum_form = density_weighted
  SourceLocation form_where_;
  bool correct_, deviatoric_;
  std::shared_ptr<PairSums> sums_;
  std::vector<double> sigma_, artificial_, spacing_;
  std::vector<double> mu_max_;
  std::uint64_t mu_revision_ = 0;  ///< Particles::revision() of mu_max_
  FieldReader<Vector> x_, v_;
  FieldReader<Scalar> m_, h_, rho_, pressure_, sound_speed_;
  FieldReader<Tensor> L_, S_, correction_;
  FieldWriter<Vector> acc_;
  FieldWriter<Scalar> energy_;
};

}  // namespace

std::unique_ptr<Module> make_neighbour_search(const Params& sph) {
  return std::make_unique<NeighbourSearch>(sph.integer("reorder_every"));
}
std::shared_ptr<PairSums> make_pair_sums() { return std::make_shared<PairSums>(); }
std::unique_ptr<Module> make_continuity(std::vector<MaterialGroups> m, const Params& sph, bool deviatoric,
                                        std::shared_ptr<PairSums> sums) {
  return std::make_unique<Continuity>(std::move(m), sph.boolean("gradient_correction"), sph.boolean("momentum_correction"),
                                      deviatoric, std::move(sums));
}
std::unique_ptr<Module> make_momentum(const Params& sph, bool deviatoric, std::shared_ptr<PairSums> sums) {
  return std::make_unique<Momentum>(sph, deviatoric, std::move(sums));
}

}  // namespace adaptsph
