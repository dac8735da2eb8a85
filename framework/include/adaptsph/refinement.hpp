#pragma once
// Adaptive refinement (paper Sect. 3.1): the interfaces of `refinement_criterion` and
// `refinement_pattern` modules, and the split patterns with their mass fractions (eqs. 18-28).
// The split itself (children's state, bookkeeping) is the framework's, in the refinement driver.
#include <adaptsph/kernel.hpp>
#include <adaptsph/module.hpp>
#include <adaptsph/neighbours.hpp>

#include <array>
#include <string>
#include <vector>

namespace adaptsph {

class Simulation;

using Offset = std::array<double, 3>;

/// A split pattern for a parent of unit smoothing length: child offsets in units of the parent h,
/// mass fractions lambda (sum 1) and h_child = alpha h_parent.
struct ADAPTSPH_API SplitPattern {
  std::string description;     ///< "hexagonal with centre, eps = 0.667, alpha = 0.95, optimised masses"
  std::vector<Offset> offsets;  ///< z = 0 in 2D
  std::vector<double> lambda;
  double alpha = 1.0;
  /// The density disturbance of eq. 24 for these lambda, in units of m_parent^2 / h_parent^q.
  double disturbance = 0.0;
};

/// The child offsets of a named pattern with total dispersion eps (units of h): "cubical" (2D: 4
/// corners of a square of edge eps; 3D: 8 corners of a cube), "triangular" and "hexagonal" (2D: 3
/// or 6 children at radius eps/2), "tetrahedral" and "octahedral" (3D: 4 or 6 at radius eps/2);
/// with `centre` a child at the parent's position comes first. Throws std::invalid_argument for a
/// name unknown in `dimension`, naming the patterns that exist there.
/// Orientation: square and cube edges along the axes; the triangle has a vertex on +y, the hexagon
/// vertices on +x and -x; the tetrahedron's vertices are the cube corners (1,1,1), (1,-1,-1),
/// (-1,1,-1), (-1,-1,1) scaled to radius eps/2; the octahedron's are on the axes.
ADAPTSPH_API std::vector<Offset> pattern_offsets(const std::string& pattern, int dimension, double eps, bool centre);
/// The pattern names that exist in a dimension.
ADAPTSPH_API std::vector<std::string> pattern_names(int dimension);

/// Eq. 24's bracket, C - 2 lambda.b + lambda.A.lambda, for a parent of unit h, by quadrature.
ADAPTSPH_API double density_disturbance(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets,
                                        double alpha, const std::vector<double>& lambda);
/// Eq. 28: the lambda minimising the disturbance subject to sum lambda = 1 (may contain
/// negative entries; callers decide whether to refuse them).
ADAPTSPH_API std::vector<double> optimal_mass_fractions(const KernelModule& kernel, int dimension,
                                                        const std::vector<Offset>& offsets, double alpha);

/// The overlap integral I = int W(x, h1) W(x - d, h2) dx of two kernels whose centres are
/// `distance` apart, the building block of C, b and A (eqs. 25-27). Gauss-Legendre with `order`
/// points on each piece where the integrand is smooth: pieces end at the support circles, at the
/// circles of radius support/2 (the joint of the M4 spline) and where those circles meet; in 2D
/// the radial pieces are mapped so that the square-root behaviour at tangencies integrates smoothly.
ADAPTSPH_API double kernel_overlap(const KernelModule& kernel, int dimension, double distance, double h1, double h2,
                                   int order = 16);

/// The alpha nearest to `alpha`, within [lower, upper], at which every optimised lambda is
/// positive, rounded away from the boundary to a multiple of 0.001 and checked; NaN when a scan in
/// steps of 0.01 finds none. The boundary itself (where the smallest lambda is 0) goes to
/// `boundary` when it is not null.
ADAPTSPH_API double nearest_positive_alpha(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets,
                                           double alpha, double lower, double upper, double* boundary = nullptr);
/// The alpha in [lower, upper] where the smallest optimised lambda changes sign, by bisection to
/// `tolerance`; the ends must have opposite signs.
ADAPTSPH_API double positive_mass_boundary(const KernelModule& kernel, int dimension, const std::vector<Offset>& offsets,
                                           double lower, double upper, double tolerance = 1e-7);

/// The interface of modules in the `refinement_pattern` category.
class ADAPTSPH_API RefinementPatternModule : public Module {
 public:
  ~RefinementPatternModule() override;  // out of line: one type_info, for dynamic_cast across libraries
  /// The pattern for this kernel, computed once and cached. Throws InputError (at the module's
  /// block) when optimised masses come out negative, naming the pattern, kernel, eps and alpha.
  virtual const SplitPattern& pattern(const KernelModule& kernel, const std::string& kernel_name,
                                      int dimension) const = 0;
};

/// The interface of modules in the `refinement_criterion` category.
class ADAPTSPH_API RefinementCriterion : public Module {
 public:
  ~RefinementCriterion() override;
  /// Sets wants[i] = 1 for each particle this criterion asks to refine (wants has one entry per
  /// particle, zero on entry). Group restrictions and limits are applied by the driver.
  virtual void evaluate(const Simulation& sim, std::vector<char>& wants) const = 0;
};

/// How children get their velocity.
enum class ChildVelocity {
  copy,         ///< v_child = v_parent: mass, momentum, angular momentum and kinetic energy exact
  interpolate,  ///< Shepard-normalised SPH interpolation at the child's position: smoother, not conserving
};

/// How children get the parent's elastic state: the deviatoric stress (`stress`, and `intact_stress`
/// of a damage model) and the density (from which the EOS makes the pressure).
enum class ChildStress {
  /// f_c = f_p + (grad f)_p . (x_c - x_p), with the Bonet-Lok corrected gradient over the parent's
  /// neighbours of its own group: exact for a linear field, and the family's mass-weighted mean is
  /// the parent's value (the pattern's mass centroid is the parent). Copying instead gives each
  /// child the state of its parent's centre, an error of h o_c . grad f; in a bent body that error
  /// is an eigenstrain the body keeps after it is unloaded (the stress is a memory of the strain).
  linear,
  /// the parent's stress; the density Shepard-interpolated (below)
  copy,
};

struct SplitOptions {
  ChildVelocity velocity = ChildVelocity::copy;
  long long step = 0;  ///< recorded in the children's `refined_at_step`
  ChildStress stress = ChildStress::linear;
};

/// Replaces each listed parent by the pattern's children, scaled by the parent's h:
///   x_c = x_p + h_p o_c,  m_c = lambda_c m_p,  h_c = alpha h_p,  level_c = level_p + 1,
///   origin_c = id_p (the family, for coarsening), refined_at_step_c = options.step.
/// With ChildStress::linear the stress, `intact_stress` and the density are reconstructed linearly
/// from the parent's neighbours of the same group (so of the same material) before the split; where
/// those neighbours do not span every direction (the correction matrix is near-singular) the stress
/// is copied and the density is the Shepard-normalised SPH interpolation
///   rho_c = sum_j m_j W(x_c - x_j, h_j) / sum_j (m_j / rho_j) W(x_c - x_j, h_j)
/// over the same particles (exact for a uniform density), as it always is with ChildStress::copy.
/// Every other field (plastic strain, damage, temperature, specific energies, a plugin's fields)
/// is copied from the parent: they are intensive, and a copy keeps them within their bounds. Parents are removed; children get fresh ids, and
/// each parent's origin and h are kept in Particles::retired so a family merge can restore it.
/// `neighbours` must be up to date for the particles as they are. Returns the children created.
ADAPTSPH_API std::size_t split_particles(Particles& particles, const std::vector<std::size_t>& parents,
                                         const SplitPattern& pattern, const Kernel& kernel,
                                         const NeighbourList& neighbours, const SplitOptions& options);

}  // namespace adaptsph
