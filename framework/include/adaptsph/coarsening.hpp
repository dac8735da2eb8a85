#pragma once
// Adaptive coarsening (paper Sect. 3.2): the interfaces of `coarsening_criterion` and
// `coarsening_strategy` modules, and the merge itself (eqs. 30-33).
#include <adaptsph/kernel.hpp>
#include <adaptsph/module.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace adaptsph {

class Simulation;

/// The interface of modules in the `coarsening_criterion` category.
class ADAPTSPH_API CoarseningCriterion : public Module {
 public:
  ~CoarseningCriterion() override;  // out of line: one type_info, for dynamic_cast across libraries
  /// Sets wants[i] = 1 for each particle this criterion would merge (zero on entry).
  virtual void evaluate(const Simulation& sim, std::vector<char>& wants) const = 0;
};

/// The interface of modules in the `coarsening_strategy` category: which particles merge.
class ADAPTSPH_API CoarseningStrategy : public Module {
 public:
  ~CoarseningStrategy() override;
  /// Sets of particle indices to merge, each of at least 2 particles, every one of them
  /// `eligible`, none in two sets. The neighbour list is up to date.
  virtual std::vector<std::vector<std::size_t>> group(const Simulation& sim, const std::vector<char>& eligible) const = 0;
};

struct MergeOptions {
  /// Eq. 33 with a scale: a merge is refused when the angular momentum it loses,
  ///   |dL| = |sum_i m_i (x_i - x) x (v_i - v)|,
  /// exceeds m h times this speed (m/s; m, x, v, h: the merged particle's): the set spins faster
  /// than this one smoothing length from its centre. dL and the scale are the same in every frame.
  double angular_momentum_tolerance = 1e-3;
  double newton_tolerance = 1e-6;  ///< on h, relative (paper Table 1)
  int newton_iterations = 20;      ///< paper Table 1
  long long step = 0;
};

struct MergeReport {
  std::size_t merges = 0;             ///< merged particles created
  std::size_t merged = 0;             ///< particles that went into them
  std::size_t families_restored = 0;  ///< merges that gave back a refined parent exactly
  std::size_t refused_angular_momentum = 0;
  std::size_t refused_smoothing_length = 0;  ///< eq. 32 had no root or Newton did not converge
  std::size_t smoothing_length_raised = 0;   ///< eq. 32 gave less than the neighbour-keeping floor
  double max_angular_momentum_error = 0.0;   ///< of the accepted merges, |dL| / (m h) in m/s
  /// Kinetic energy after minus before, over the accepted merges, summed particle by particle;
  /// by eq. 31 it is minus the energy of the velocity spread, 1/2 sum_i m_i |v_i - v|^2, which
  /// goes into the merged particle's internal energy.
  double kinetic_energy_change = 0.0;
  double velocity_spread_energy = 0.0;
};

/// Merges each set into one particle:
///   m = sum m_i (eq. 30), x = sum m_i x_i / m, v = sum m_i v_i / m (eq. 31),
///   h: the root of m W(0, h) = sum_i m_i W(x - x_i, h_i) (eq. 32) by Newton-Raphson on ln h,
///     raised where needed to the constituents' mass-weighted mean ratio of h to spacing
///     (spacing = volume^(1/d)), so the merged particle keeps their neighbour count,
///   density: m / sum_i (m_i / rho_i) (the constituents' volume is kept),
///   internal_energy: the mass-weighted mean plus the kinetic energy of the velocity spread,
///     1/2 sum_i m_i |v_i - v|^2 / m, so the total energy is kept,
///   damage: the largest of the constituents' (damage never heals),
///   every other field: the mass-weighted mean (exact for the totals of specific quantities such
///   as the internal energy), `refined_at_step` the latest of the constituents'.
/// A set that is one whole family of fresh children (all present, same origin and level) gives
/// back its parent: its id, origin, level and h as they were before the split. Other merges get a
/// fresh id, origin = own id and level = min_i level_i - 1; the families of their constituents can
/// no longer be restored and leave Particles::retired. Every set must lie inside one group (throws
/// std::invalid_argument otherwise): a material is a set of groups, so a merge never mixes two.
ADAPTSPH_API MergeReport merge_particles(Particles& particles, const std::vector<std::vector<std::size_t>>& sets,
                                         const Kernel& kernel, const MergeOptions& options);

}  // namespace adaptsph
