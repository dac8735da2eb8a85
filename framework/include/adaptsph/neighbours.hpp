#pragma once
// Neighbour search for particles with variable smoothing length: a cell-linked list, built in
// parallel, kept as a Verlet list with a skin so it is rebuilt only when particles have moved
// far enough (or the particle set or smoothing lengths changed).
//
// Build. With H = max_i h_i, the skin length is s = skin * support * H and every listed pair is
// closer than R = support * H + s. The reach of particle i is r_i = support * h_i + s; particle i
// scans k_i = ceil(r_i / c) cells either side of its own per axis, c the cell side. A pair is
// found by the scan of the particle with the larger reach; when only that scan finds it, that
// particle also writes itself into the other's list, so j is listed for i iff i is for j.
// c is the one of R, R / 2 and the reach of the 90th-percentile particle (at least R / 8) whose
// scans cover the least volume, sum_i w_i (2 k_i + 1)^d c^d with w_i = 3 for the k_i above the
// smallest (those scans also give pairs away): one h for all gives R / 2 (5^d cells of (R/2)^d,
// 58 % of the volume of 3^d cells of R^d in 3D), and a few large (merged) particles do not make
// every particle scan 2^d times the volume.
// Particles are binned by sorting on their integer cell coordinates: a counting sort over a dense
// grid when the occupied bounding box holds at most about 2n cells, otherwise a sort of the
// occupied cells only (with binary search to find a neighbouring cell), so memory stays O(n)
// whatever the extent of the box (a particle flying off to 1e6 m, or 1e300 m, costs nothing).
// The pair (i, j) is listed, in both directions, when
//     |x_i - x_j|^2 < (support * max(h_i, h_j) + s)^2          (positions and h at the build),
// which holds for every true pair |x_i - x_j| < support * max(h_i, h_j) and only for pairs closer
// than R. The query is one OpenMP pass: each particle's scan writes its candidates straight into
// a page of a pool (room for its whole stencil is taken, what it fills is kept), then sorts them
// by index; rows given entries by longer scans are written anew, merged with them. So the list
// does not depend on the number of threads (nor on c).
//
// Rebuild criterion (update). The list is rebuilt (or patched, below) when
//   - it was never built, or the particle set changed: a different count or different ids
//     (append, remove, reordering), or the dimension changed; or
//   - max_i ( |x_i - x_i,build| + support * max(0, h_i - h_i,build) ) > s / 2
//     (or that quantity is not a number: a non-finite position or h).
// Otherwise the list is kept: then for any pair, |x_i - x_j|_build <= |x_i - x_j| + d_i + d_j and
// support * max(h_i, h_j) <= support * max(h_i, h_j)_build + support * max(dh_i, dh_j), so a pair
// that is a true neighbour now was within support * max(h_i, h_j)_build + s at the build and is
// listed. The list then still holds every true pair, plus some farther ones; pair loops must
// test the distance themselves (they do anyway, W vanishes beyond the support).
//
// Patch (update, when the particle set changed). Where refinement or coarsening replaced a few
// particles (and the particles were reordered after it, or not), the list is patched rather than
// rebuilt (unless Settings::patch is false): the other particles keep their rows (in their new
// indices, without the removed), and only the new ones (ids the last list did not have) are
// searched for, in cells of the largest listed distance around each. A new particle m and another
// particle k are listed when
//     |x_m - x_k| < support * max(h_m, h_k,ref) + s + d,
// h_k,ref the larger of k's h now and at its reference (the build or patch that listed it), d the
// largest drift (the rebuild criterion's quantity) of the other particles since theirs. Then each
// particle's drift since its own reference stays the rebuild criterion: for a pair of k, which had
// drifted by up to d when m was listed, and m, a true pair before the next rebuild was closer than
// support * max(h_m, h_k,ref) + s + d at the patch. A full build instead when the largest h changed
// (the skin and search radius follow it), a drift is already past s / 2, more than a quarter of
// the particles are new, none is new but the others were reordered (every row would be sorted
// anew), the new particles' scans would visit more particles than the list holds
// pairs (each scans the largest reach, where a build's scans are each a particle's own), the
// ids span more than 4 (n_old + n_new) (their look-up table), or the cells around the particles
// would be too many for a dense grid. Like a built list, a patched one holds every true pair and
// some farther ones, which the pair loops skip: their sums are the same bit for bit.
//
// Errors: a non-finite position, or a non-finite or negative h, throws std::runtime_error naming
// the particle id; settings with support <= 0 or skin < 0 throw std::invalid_argument; more than
// 2^32 - 1 particles throw std::length_error.
#include <adaptsph/particles.hpp>

#include <cstdint>
#include <span>
#include <vector>

namespace adaptsph {

class ADAPTSPH_API NeighbourList {
 public:
  /// Where a particle's candidates are: entries offset .. offset + size of a page, the ones
  /// greater than its own index from offset + upper on.
  struct Row {
    std::uint32_t page = 0, offset = 0, size = 0, upper = 0;
  };
  /// The rows, each contiguous in one page of a pool kept from build to build (so that a build
  /// writes each row once, with no counting pass and no allocation once the pool is large enough).
  struct Rows {
    std::vector<Row> row;
    std::vector<std::vector<std::uint32_t>> pages;
  };

  struct Settings {
    double support = 2.0;  ///< kernel support in units of h
    double skin = 0.1;     ///< extra search radius, as a fraction of the largest support radius
    bool patch = true;     ///< patch the list for a changed particle set where it can (above)
  };

  NeighbourList() = default;
  explicit NeighbourList(Settings s) : settings_(s) {}

  /// Rebuilds (or patches, see Patch above) if needed; returns true if the list changed. After it,
  /// every pair (i, j), i != j, with
  /// |x_i - x_j| < support * max(h_i, h_j) is listed, in both directions (the list may hold
  /// more pairs, up to the skin).
  bool update(const Particles& particles);
  /// Rebuilds unconditionally.
  void build(const Particles& particles);
  /// The order a build now would bin the particles in (cells by (z, y, x), index order within a
  /// cell; order[k] is the k-th): particles stored in it are found in index order, so the build
  /// has (almost) nothing to sort, and neighbours lie close in memory for the pair loops.
  std::vector<std::uint32_t> cell_order(const Particles& particles) const;

  /// Candidate neighbours of particle i, sorted by index.
  std::span<const std::uint32_t> of(std::size_t i) const {
    const Row& r = rows_.row[i];
    return {rows_.pages[r.page].data() + r.offset, r.size};
  }
  /// The candidates j > i of particle i (the tail of of(i)): each pair once, for loops that
  /// evaluate a pair and add it to both particles.
  std::span<const std::uint32_t> upper(std::size_t i) const {
    const Row& r = rows_.row[i];
    return {rows_.pages[r.page].data() + r.offset + r.upper, r.size - r.upper};
  }
  std::size_t particle_count() const { return rows_.row.size(); }
  std::size_t pair_count() const { return pairs_; }
  std::uint64_t builds() const { return builds_; }
  /// Patches so far (update() for a changed particle set, above); builds() does not count them.
  std::uint64_t patches() const { return patches_; }
  /// Wall time of all builds and patches so far, in seconds (whoever asked for them: the neighbour
  /// search stage, or refinement and coarsening, which change the particle set).
  double build_seconds() const { return build_seconds_; }
  const Settings& settings() const { return settings_; }
  /// Bound on listed distances at the last build: support * h_max + skin_length().
  double search_radius() const { return built_radius_; }
  /// The side of the cells at the last build (search_radius() or less; see the build above).
  double cell_size() const { return cell_size_; }
  /// The skin at the last build, skin * support * h_max (m); update() rebuilds past half of it.
  double skin_length() const { return skin_length_; }

 private:
  bool patch(const Particles& particles);  ///< false: a build is needed (nothing was changed)

  Settings settings_;
  Rows rows_;
  std::size_t pairs_ = 0;
  // State at the last build, to decide when the next is due.
  std::vector<double> built_position_, built_h_;
  std::vector<std::int64_t> built_ids_;
  int built_dimension_ = 0;
  double built_radius_ = 0.0;  ///< search radius used, support * h_max + skin
  double cell_size_ = 0.0;
  double skin_length_ = 0.0;
  std::uint64_t builds_ = 0, patches_ = 0;
  double build_seconds_ = 0.0;
};

/// Stores the particles in list.cell_order() unless they are already; true if it moved them.
/// Called at the start, every [SPH] reorder_every steps and where the particle set has just
/// changed (refinement, coarsening): points that are the same in a run and in its restart, so a
/// restarted run reorders exactly as the original. So particle k is not the k-th created: find a
/// particle by its id.
ADAPTSPH_API bool store_in_cell_order(Particles& particles, const NeighbourList& list);

}  // namespace adaptsph
