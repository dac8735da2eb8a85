#pragma once
// The SPH equations for continua that every material scene shares: neighbour search, continuity
// (eq. 4) with the velocity gradient, and momentum (eq. 3) with optional artificial viscosity and
// artificial stress. The framework adds these when the deck has [Materials].
#include <adaptsph/module.hpp>

#include <memory>
#include <vector>

namespace adaptsph {

/// The [SPH] block: scheme options, each off unless the deck asks.
const Schema& sph_schema();

struct MaterialGroups {
  std::string name;                 ///< the [Materials/<name>] block
  std::vector<std::string> groups;  ///< empty: every particle
};

class PairSums;
/// The per-particle records the pair loops sum into: continuity and momentum use them in turn,
/// each within its own call, so one is shared (it is the largest scratch array of a step).
std::shared_ptr<PairSums> make_pair_sums();

/// Brings the neighbour list up to date (stage neighbour_search), storing the particles in cell
/// order first at the start and every [SPH] reorder_every steps.
std::unique_ptr<Module> make_neighbour_search(const Params& sph);
/// Continuity and velocity gradient (stage density), and the start-of-step half of the stress power
/// (with_deviatoric_stress: the stress field takes part); checks every particle has one material.
std::unique_ptr<Module> make_continuity(std::vector<MaterialGroups> materials, const Params& sph,
                                        bool with_deviatoric_stress, std::shared_ptr<PairSums> sums);
/// Momentum equation and the CFL time step (stage acceleration).
std::unique_ptr<Module> make_momentum(const Params& sph, bool with_deviatoric_stress, std::shared_ptr<PairSums> sums);

}  // namespace adaptsph
