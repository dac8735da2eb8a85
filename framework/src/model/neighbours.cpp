#include <adaptsph/dimension.hpp>
#include <adaptsph/neighbours.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>

#include <omp.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

namespace adaptsph {

namespace {

/// A cell coordinate: 4 bytes, since D of them per particle are among a build's largest temporary arrays.
using CellIndex = std::int32_t;

/// Cell coordinates are clamped here (2^30), so that |x - x_min| / cell of any size, even infinite,
/// converts safely. Clamping is monotone and shrinks differences, so two particles whose cell
/// coordinates differ by at most k per axis still do after it: it can only merge far cells, which
/// adds candidates that the distance test then rejects.
constexpr CellIndex kMaxCell = CellIndex(1) << 30;

/// Entries per page of candidates (1 MiB); a row longer than that gets a page of its own size.
constexpr std::size_t kNeighbourPage = std::size_t(1) << 18;

/// The particles in cell order (cells sorted lexicographically by (z, y, x)), index-ordered
/// within a cell; positions and h copied in that order for locality.
template <int D>
struct Binned {
  std::vector<std::uint32_t> index;  ///< original index of the k-th particle
  std::array<std::vector<double>, D> position;  ///< one array per axis (vectorises the distance tests)
  std::vector<double> reach2;        ///< (support * h + skin)^2: a pair is listed if closer than the larger
  const CellIndex* cell = nullptr;   ///< D cell coordinates per particle (by original index), each in [0, extent)
  const CellIndex* cell_of(std::uint32_t k) const { return cell + std::size_t(index[k]) * D; }
  std::vector<std::int32_t> range;   ///< Reach::range of each particle
};

/// A contiguous run of binned particles: the cells x_lo .. x_hi of one row (fixed y, z).
struct Run {
  std::uint32_t begin = 0, end = 0;
};

/// Dense grid: every cell of the bounding box, cell_start[c] .. cell_start[c + 1] its particles.
/// Only used when the box holds few cells (at most about 2n), so its memory is O(n).
struct DenseGrid {
  std::array<std::int64_t, 3> extent{1, 1, 1};
  std::vector<std::uint32_t> cell_start;
  std::int64_t linear(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return x + extent[0] * (y + extent[1] * z);
  }
  Run row(std::int64_t x_lo, std::int64_t x_hi, std::int64_t y, std::int64_t z) const {
    return {cell_start[linear(x_lo, y, z)], cell_start[linear(x_hi, y, z) + 1]};
  }
};

/// Key of a cell, ordered as (z, y, x): the linear index when the box's cell count fits in 64 bits.
struct PackedKey {
  using type = std::uint64_t;
  std::uint64_t ex = 1, ey = 1;
  type operator()(std::int64_t x, std::int64_t y, std::int64_t z) const {
    return static_cast<std::uint64_t>(x) + ex * (static_cast<std::uint64_t>(y) + ey * static_cast<std::uint64_t>(z));
  }
};

/// The same order for boxes of any size.
struct TupleKey {
  using type = std::array<std::int64_t, 3>;
  type operator()(std::int64_t x, std::int64_t y, std::int64_t z) const { return {z, y, x}; }
};

/// Sparse grid: the occupied cells only, sorted, found by binary search.
template <class Key>
struct SparseGrid {
  Key key;
  std::vector<typename Key::type> cells;  ///< occupied cells, ascending
  std::vector<std::uint32_t> cell_start;  ///< cells.size() + 1 entries
  Run row(std::int64_t x_lo, std::int64_t x_hi, std::int64_t y, std::int64_t z) const {
    auto lo = std::lower_bound(cells.begin(), cells.end(), key(x_lo, y, z));
    auto hi = std::upper_bound(lo, cells.end(), key(x_hi, y, z));
    return {cell_start[lo - cells.begin()], cell_start[hi - cells.begin()]};
  }
};

/// The runs of binned particles in the (2 range + 1)^D cells around a cell, one per row.
template <int D>
struct Stencil {
  std::array<std::int64_t, D> cell{};
  std::int64_t range = -1;  ///< -1: not computed yet
  std::vector<Run> runs;

  template <class Grid>
  void compute(const Grid& grid, const CellIndex* c, std::int64_t k, const std::array<std::int64_t, 3>& extent) {
    for (int a = 0; a < D; ++a) cell[a] = c[a];
    range = k;
    runs.clear();
    std::int64_t x_lo = std::max<std::int64_t>(c[0] - k, 0), x_hi = std::min(c[0] + k, extent[0] - 1);
    std::int64_t y_lo = std::max<std::int64_t>(c[1] - k, 0), y_hi = std::min(c[1] + k, extent[1] - 1);
    std::int64_t z_lo = D == 3 ? std::max<std::int64_t>(c[2] - k, 0) : 0;
    std::int64_t z_hi = D == 3 ? std::min(c[2] + k, extent[2] - 1) : 0;
    for (std::int64_t z = z_lo; z <= z_hi; ++z)
      for (std::int64_t y = y_lo; y <= y_hi; ++y) {
        Run r = grid.row(x_lo, x_hi, y, z);
        if (r.begin < r.end) runs.push_back(r);
      }
  }
  bool holds(const CellIndex* c, std::int64_t k) const {
    if (range != k) return false;
    for (int a = 0; a < D; ++a)
      if (cell[a] != c[a]) return false;
    return true;
  }
};

/// The search parameters of one build: the pair test and the cell size.
struct Reach {
  double support = 0.0, skin = 0.0;  ///< skin as a length
  double cell = 0.0;                 ///< cell side
  /// The cells a particle of smoothing length h scans either side of its own, per axis: enough to
  /// cover its reach support * h + skin (at least 1, so that a particle whose reach is within one
  /// cell is always found by its neighbours' scans).
  std::int64_t range(double h) const {
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil((support * h + skin) / cell)));
  }
};

/// Whether binned particles k and m are listed: |x_k - x_m|^2 < (support * max(h_k, h_m) + skin)^2,
/// the larger of their squared reaches (the reach grows with h, so it is the reach of the larger h).
template <int D>
inline bool close(const Binned<D>& b, std::uint32_t k, std::uint32_t m) {
  double r2 = 0.0;
  for (int a = 0; a < D; ++a) {
    double d = b.position[a][k] - b.position[a][m];
    r2 += d * d;
  }
  return r2 < std::max(b.reach2[k], b.reach2[m]);
}

/// Whether binned particle m lies within `range` cells of binned particle k on every axis.
template <int D>
inline bool within(const Binned<D>& b, std::uint32_t k, std::uint32_t m, std::int64_t range) {
  for (int a = 0; a < D; ++a) {
    std::int64_t d = std::int64_t(b.cell_of(k)[a]) - b.cell_of(m)[a];
    if (d > range || d < -range) return false;
  }
  return true;
}

/// Writes the original index of each candidate j of binned particle k found by its own scan, in cell
/// order, from `out` on (room for the whole stencil); returns the end. The particles of a run are
/// taken in chunks, in two passes. The first computes |x_k - x_m|^2 minus the pair's squared reach
/// for each, without a jump or a dependence between particles, so that it is vectorised (a compare
/// is not, with SSE2 alone: its mask does not convert to an integer in vector registers). The
/// difference is negative exactly when the pair is close: a difference of two doubles is zero only
/// when they are equal. The second pass writes each particle and keeps it (the sign bit) or lets
/// the next overwrite it. About a quarter of a scan is kept, in no order a branch predictor could
/// learn. Side by side, one thread, the two passes took the 3D list build (bench_neighbours
/// BM_BuildCellOrder) from 52 to 40 ms and the 2D one from 16.8 to 15.6 ms.
template <int D>
inline std::uint32_t* candidates(const Binned<D>& b, const Stencil<D>& stencil, std::uint32_t k, std::uint32_t* out) {
  constexpr std::uint32_t kChunk = 64;
  double excess[kChunk];
  double xk[D];
  for (int a = 0; a < D; ++a) xk[a] = b.position[a][k];
  const double reach2k = b.reach2[k];
  for (const Run run : stencil.runs)
    for (std::uint32_t start = run.begin; start < run.end; start += kChunk) {
      const int count = static_cast<int>(std::min(kChunk, run.end - start));
      const double* __restrict x = b.position[0].data() + start;
      const double* __restrict y = b.position[1].data() + start;
      const double* __restrict z = b.position[D - 1].data() + start;
      const double* __restrict reach2 = b.reach2.data() + start;
      for (int q = 0; q < count; ++q) {
        const double dx = xk[0] - x[q], dy = xk[1] - y[q], dz = D == 3 ? xk[D - 1] - z[q] : 0.0;
        const double r2 = D == 3 ? dx * dx + dy * dy + dz * dz : dx * dx + dy * dy;
        excess[q] = r2 - (reach2k > reach2[q] ? reach2k : reach2[q]);
      }
      if (k - start < static_cast<std::uint32_t>(count)) excess[k - start] = 0.0;  // k itself
      const std::uint32_t* index = b.index.data() + start;
      for (int q = 0; q < count; ++q) {
        *out = index[q];
        out += std::bit_cast<std::uint64_t>(excess[q]) >> 63;
      }
    }
  return out;
}

/// For a particle k scanning more than one cell either side: calls give(m) for each candidate m
/// in its scan whose own, shorter scan does not reach k. Then k is m's candidate too (the test
/// uses the larger h), and only k can list it for m.
template <int D, class Give>
inline void reverse_candidates(const Binned<D>& b, const Stencil<D>& stencil, std::uint32_t k, Give&& give) {
  for (const Run run : stencil.runs)
    for (std::uint32_t m = run.begin; m < run.end; ++m)
      if (m != k && !within<D>(b, k, m, b.range[m]) && close<D>(b, k, m)) give(m);
}

/// Sorts a row by index: by insertion while that is cheap (particles stored in cell order, as
/// NeighbourList::cell_order gives, are found in index order or nearly), else by std::sort.
inline void sort_row(std::uint32_t* begin, std::uint32_t* end) {
  std::size_t moves = 0;
  const std::size_t budget = 2 * static_cast<std::size_t>(end - begin) + 8;
  for (std::uint32_t* i = begin + 1; i < end; ++i) {
    const std::uint32_t v = *i;
    std::uint32_t* j = i;
    for (; j > begin && *(j - 1) > v; --j) {
      *j = *(j - 1);
      if (++moves > budget) {
        *(j - 1) = v;  // the row is a permutation of itself again
        std::sort(begin, end);
        return;
      }
    }
    *j = v;
  }
}

/// One thread's place in the page pool: rows are written one after another into the page it
/// holds; a row that might not fit takes the next page of the pool (or a new one).
struct PageCursor {
  std::vector<std::vector<std::uint32_t>>& pool;
  std::size_t& next;  ///< the pool's first page not yet handed out (shared by the threads)
  std::uint32_t page = 0, used = 0;
  std::uint32_t* data = nullptr;
  std::size_t capacity = 0;

  /// Room for a row of up to `count` entries.
  std::uint32_t* room(std::size_t count) {
    if (data != nullptr && used + count <= capacity) return data + used;
#pragma omp critical(adaptsph_neighbour_pages)
    {
      if (next == pool.size()) pool.emplace_back();
      std::vector<std::uint32_t>& p = pool[next];
      if (p.size() < std::max(kNeighbourPage, count)) p.resize(std::max(kNeighbourPage, count));
      page = static_cast<std::uint32_t>(next++);
      data = p.data();
      capacity = p.size();
    }
    used = 0;
    return data;
  }
};

/// One pass: each particle's candidates are found by its own scan and written straight into a
/// page as its row (room for its whole stencil is taken, what it fills is kept), then sorted.
///
/// A particle scans the cells within its own range (Reach::range), so the pair (i, j) is found by
/// the scan of i when j lies within range_i cells of i, and by the scan of j when i lies within
/// range_j cells of j. It is listed for i if i's scan finds it, and otherwise, when j's (longer)
/// scan does, j gives it to i: after the pass, each row that was given entries is written anew,
/// merged with them. Then j is in i's list iff i is in j's, and every pair closer than the larger
/// reach is found by the scan of the particle with the larger reach.
template <int D, class Grid>
void query(const Grid& grid, const Binned<D>& b, const std::array<std::int64_t, 3>& extent,
           NeighbourList::Rows& rows) {
  const std::size_t n = b.index.size();
  const std::int64_t ni = static_cast<std::int64_t>(n);
  rows.row.assign(n, {});
  std::size_t next = 0;
  // Only a particle scanning farther than some other can find a pair that the other's scan misses.
  const std::int32_t shortest = n == 0 ? 0 : *std::min_element(b.range.begin(), b.range.end());
  std::vector<std::pair<std::uint32_t, std::uint32_t>> given;  // (row, entry), original indices
  // Each thread walks a contiguous range of binned particles, so consecutive particles mostly
  // share a cell and the stencil (a few lookups) is reused.
#pragma omp parallel if (n >= kMinParallelLoop)
  {
    Stencil<D> stencil;
    PageCursor cursor{rows.pages, next};
    std::vector<std::pair<std::uint32_t, std::uint32_t>> gives;
#pragma omp for schedule(static)
    for (std::int64_t k = 0; k < ni; ++k) {
      const auto kk = static_cast<std::uint32_t>(k);
      const std::int64_t range = b.range[k];
      const CellIndex* ck = b.cell_of(kk);
      if (!stencil.holds(ck, range)) stencil.compute(grid, ck, range, extent);
      std::size_t population = 0;
      for (const Run run : stencil.runs) population += run.end - run.begin;
      std::uint32_t* begin = cursor.room(population);
      std::uint32_t* out = candidates<D>(b, stencil, kk, begin);
      sort_row(begin, out);
      const auto size = static_cast<std::uint32_t>(out - begin);
      rows.row[b.index[k]] = {cursor.page, cursor.used, size, 0};
      cursor.used += size;
      if (range > shortest)
        reverse_candidates<D>(b, stencil, kk, [&](std::uint32_t m) { gives.emplace_back(b.index[m], b.index[k]); });
    }
#pragma omp critical(adaptsph_neighbour_given)
    given.insert(given.end(), gives.begin(), gives.end());
  }
  if (!given.empty()) {
    // Rewrite each row that was given entries, merged with them (sorted, so in any thread order).
    std::sort(given.begin(), given.end());
    PageCursor cursor{rows.pages, next};
    for (std::size_t a = 0; a < given.size();) {
      std::size_t e = a;
      while (e < given.size() && given[e].first == given[a].first) ++e;
      NeighbourList::Row& r = rows.row[given[a].first];
      std::uint32_t* out = cursor.room(r.size + (e - a));
      const std::uint32_t* own = rows.pages[r.page].data() + r.offset;
      std::uint32_t* end = out;
      for (std::size_t q = 0, o = 0; q < e - a || o < r.size;)
        *end++ = (o < r.size && (q == e - a || own[o] < given[a + q].second)) ? own[o++] : given[a + q++].second;
      r = {cursor.page, cursor.used, static_cast<std::uint32_t>(end - out), 0};
      cursor.used += r.size;
      a = e;
    }
  }
}

std::string describe(std::int64_t id) { return "particle id " + std::to_string(id); }

/// Copies the particles in cell order given the permutation `order`.
template <int D>
void gather(Binned<D>& b, const std::vector<std::uint32_t>& order, const double* x, const double* h,
            const std::vector<CellIndex>& cell, const Reach& g) {
  const std::size_t n = order.size();
  b.index = order;
  for (auto& axis : b.position) axis.resize(n);
  b.reach2.resize(n);
  b.range.resize(n);
  b.cell = cell.data();
  const std::int64_t ni = static_cast<std::int64_t>(n);
#pragma omp parallel for if (n >= kMinParallelLoop)
  for (std::int64_t k = 0; k < ni; ++k) {
    std::size_t i = order[k];
    for (int a = 0; a < D; ++a) {
      b.position[a][k] = x[i * D + a];
    }
    const double reach = g.support * h[i] + g.skin;
    b.reach2[k] = reach * reach;
    b.range[k] = static_cast<std::int32_t>(g.range(h[i]));
  }
}

/// What build_list makes: the rows, or (order set) only the order it bins the particles in.
struct Output {
  NeighbourList::Rows* rows = nullptr;
  std::vector<std::uint32_t>* order = nullptr;
};

template <int D, class Key>
void build_sparse(const Key& key, const double* x, const double* h, const std::vector<CellIndex>& cell,
                  const std::array<std::int64_t, 3>& extent, const Reach& g, const Output& out) {
  const std::size_t n = cell.size() / D;
  std::vector<std::pair<typename Key::type, std::uint32_t>> sorted(n);
  const std::int64_t ni = static_cast<std::int64_t>(n);
#pragma omp parallel for if (n >= kMinParallelLoop)
  for (std::int64_t i = 0; i < ni; ++i) {
    const CellIndex* c = cell.data() + i * D;
    sorted[i] = {key(c[0], c[1], D == 3 ? c[2] : 0), static_cast<std::uint32_t>(i)};
  }
  std::sort(sorted.begin(), sorted.end());  // by cell, then index: deterministic
  SparseGrid<Key> grid;
  grid.key = key;
  std::vector<std::uint32_t> order(n);
  for (std::size_t k = 0; k < n; ++k) {
    order[k] = sorted[k].second;
    if (k == 0 || sorted[k].first != sorted[k - 1].first) {
      grid.cells.push_back(sorted[k].first);
      grid.cell_start.push_back(static_cast<std::uint32_t>(k));
    }
  }
  grid.cell_start.push_back(static_cast<std::uint32_t>(n));
  sorted = {};
  if (out.order) {
    *out.order = std::move(order);
    return;
  }
  Binned<D> b;
  gather<D>(b, order, x, h, cell, g);
  query<D>(grid, b, extent, *out.rows);
}

/// Integer cell coordinates of side `side` (D per particle), relative to the lowest corner, and
/// the extent of the occupied box in cells.
template <int D>
std::vector<CellIndex> cell_coordinates(const double* x, std::size_t n, double side, std::array<std::int64_t, 3>& extent) {
  std::array<double, D> lo;
  lo.fill(std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < D; ++a) lo[a] = std::min(lo[a], x[i * D + a]);
  std::vector<CellIndex> cell(n * D);
  const std::int64_t ni = static_cast<std::int64_t>(n);
#pragma omp parallel for if (n >= kMinParallelLoop)
  for (std::int64_t i = 0; i < ni; ++i)
    for (int a = 0; a < D; ++a) {
      double q = std::floor((x[i * D + a] - lo[a]) / side);  // >= 0, possibly +inf
      cell[i * D + a] = q < static_cast<double>(kMaxCell) ? static_cast<CellIndex>(q) : kMaxCell;
    }
  extent = {1, 1, 1};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < D; ++a) extent[a] = std::max<std::int64_t>(extent[a], std::int64_t(cell[i * D + a]) + 1);
  return cell;
}

/// Counting sort into a dense grid of box_cells cells (stable: index order within a cell); returns
/// the order, order[k] the k-th particle binned.
template <int D>
std::vector<std::uint32_t> bin_dense(const std::vector<CellIndex>& cell, std::size_t box_cells, DenseGrid& grid) {
  const std::size_t n = cell.size() / D;
  grid.cell_start.assign(box_cells + 1, 0);
  std::vector<std::size_t> linear(n);
  for (std::size_t i = 0; i < n; ++i) {
    const CellIndex* c = cell.data() + i * D;
    linear[i] = static_cast<std::size_t>(grid.linear(c[0], c[1], D == 3 ? c[2] : 0));
    ++grid.cell_start[linear[i] + 1];
  }
  for (std::size_t c = 0; c < box_cells; ++c) grid.cell_start[c + 1] += grid.cell_start[c];
  std::vector<std::uint32_t> order(n), fill(grid.cell_start.begin(), grid.cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[linear[i]]++] = static_cast<std::uint32_t>(i);
  return order;
}

template <int D>
void build_list(const double* x, const double* h, std::size_t n, const Reach& g, const Output& out) {
  std::array<std::int64_t, 3> extent{1, 1, 1};
  const std::vector<CellIndex> cell = cell_coordinates<D>(x, n, g.cell, extent);

  // Cells in the bounding box, saturating at 2^64.
  const std::uint64_t umax = std::numeric_limits<std::uint64_t>::max();
  std::uint64_t box_cells = 1;
  for (int a = 0; a < D; ++a) {
    std::uint64_t e = static_cast<std::uint64_t>(extent[a]);
    box_cells = box_cells > umax / e ? umax : box_cells * e;
  }

  if (box_cells <= 2 * static_cast<std::uint64_t>(n) + 64) {
    DenseGrid grid;
    grid.extent = extent;
    std::vector<std::uint32_t> order = bin_dense<D>(cell, static_cast<std::size_t>(box_cells), grid);
    if (out.order) {
      *out.order = std::move(order);
      return;
    }
    Binned<D> b;
    gather<D>(b, order, x, h, cell, g);
    query<D>(grid, b, extent, *out.rows);
  } else if (box_cells < umax) {
    PackedKey key;
    key.ex = static_cast<std::uint64_t>(extent[0]);
    key.ey = static_cast<std::uint64_t>(extent[1]);
    build_sparse<D>(key, x, h, cell, extent, g, out);
  } else {
    build_sparse<D>(TupleKey{}, x, h, cell, extent, g, out);
  }
}

/// The cell side (the header's Build paragraph): of R, R / 2 and the reach of the 90th-percentile
/// particle (at least R / 8, so that tiny or zero h do not make cells much finer than the particle
/// spacing), the one whose scans cover the least volume, sum_i w_i (2 k_i + 1)^d c^d. A scan
/// farther than the shortest costs about three times as much per cell (it also gives pairs away,
/// in both passes), hence the weight w_i = 3 for those, 1 for the others.
double choose_cell_size(const double* h, std::size_t n, int d, double support, double skin, double radius) {
  std::vector<double> sorted(h, h + n);
  const std::size_t q = n * 9 / 10;  // the 90th percentile
  std::nth_element(sorted.begin(), sorted.begin() + q, sorted.end());
  const double percentile = std::max(support * sorted[q] + skin, radius / 8.0);
  const std::int64_t ni = static_cast<std::int64_t>(n);
  auto volume = [&](double c) {
    const Reach g{support, skin, c};
    std::int64_t shortest = std::numeric_limits<std::int64_t>::max();
#pragma omp parallel for reduction(min : shortest) if (n >= kMinParallelLoop)
    for (std::int64_t i = 0; i < ni; ++i) shortest = std::min(shortest, g.range(h[i]));
    std::uint64_t cells = 0;  // an integer, so that the choice is the same on any thread count
#pragma omp parallel for reduction(+ : cells) if (n >= kMinParallelLoop)
    for (std::int64_t i = 0; i < ni; ++i) {
      const std::int64_t k = g.range(h[i]);
      const auto w = static_cast<std::uint64_t>(2 * k + 1);
      cells += (k > shortest ? 3 : 1) * (d == 2 ? w * w : w * w * w);
    }
    const double ratio = c / radius;
    return static_cast<double>(cells) * (d == 2 ? ratio * ratio : ratio * ratio * ratio);
  };
  double best = radius, least = volume(radius);
  for (double c : {0.5 * radius, percentile}) {
    const double v = c < radius ? volume(c) : least;
    if (v < least) {
      least = v;
      best = c;
    }
  }
  return best;
}

}  // namespace

namespace {

/// Sets each row's start of the neighbours j > i (Row::upper, rows sorted by index); returns the
/// list's entries. For the rows a build or a patch has just written.
std::size_t mark_upper_halves(NeighbourList::Rows& rows) {
  std::size_t pairs = 0;
  const std::int64_t ni = static_cast<std::int64_t>(rows.row.size());
#pragma omp parallel for reduction(+ : pairs) if (rows.row.size() >= kMinParallelLoop)
  for (std::int64_t i = 0; i < ni; ++i) {
    NeighbourList::Row& r = rows.row[i];
    const std::uint32_t* row = rows.pages[r.page].data() + r.offset;
    r.upper = static_cast<std::uint32_t>(std::upper_bound(row, row + r.size, std::uint32_t(i)) - row);
    pairs += r.size;
  }
  return pairs;
}

/// The rebuild criterion's drift of a particle since its reference (x_ref, h_ref): NaN stays NaN.
inline double drift_since(const double* x, const double* x_ref, int d, double h, double h_ref, double support) {
  double grow = h - h_ref;  // a shrinking h never invalidates the list
  if (grow < 0.0) grow = 0.0;
  return std::sqrt(squared_distance(x, x_ref, d)) + support * grow;
}

/// The lengths of a build for these particles (the header's Build paragraph), after checking them.
struct Lengths {
  double skin = 0.0, radius = 0.0, cell = 0.0;
};

Lengths lengths_for(const Particles& particles, const NeighbourList::Settings& settings, bool choose_cells = true) {
  const double support = settings.support, skin = settings.skin;
  if (!(support > 0.0) || !std::isfinite(support))
    throw std::invalid_argument("neighbour search: the kernel support must be positive, not " + std::to_string(support));
  if (!(skin >= 0.0) || !std::isfinite(skin))
    throw std::invalid_argument("neighbour search: the skin must be zero or positive, not " + std::to_string(skin));
  const std::size_t n = particles.size();
  if (n >= std::numeric_limits<std::uint32_t>::max())
    throw std::length_error("neighbour search: at most 2^32 - 2 particles, not " + std::to_string(n));
  const int d = particles.dimension();
  const std::vector<double>& x = particles.field("position").data;
  const std::vector<double>& h = particles.field("h").data;

  double h_max = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    for (int a = 0; a < d; ++a)
      if (!std::isfinite(x[i * d + a]))
        // The state went non-finite within the step (the run loop checks it after the step): a
        // run that stops with a diagnosis, not an internal error.
        throw RunError("neighbour search: " + describe(particles.id[i]) + " has a non-finite position");
    if (!std::isfinite(h[i]) || h[i] < 0.0)
      throw RunError("neighbour search: " + describe(particles.id[i]) + " has smoothing length " +
                               std::to_string(h[i]) + " (it must be finite and not negative)");
    h_max = std::max(h_max, h[i]);
  }
  Lengths l;
  l.skin = skin * support * h_max;
  l.radius = support * h_max + l.skin;
  if (!std::isfinite(l.radius))
    throw std::runtime_error("neighbour search: the search radius overflows (h_max = " + std::to_string(h_max) + ")");
  if (choose_cells)
    l.cell = n == 0 || l.radius == 0.0 ? l.radius : choose_cell_size(h.data(), n, d, support, l.skin, l.radius);
  return l;
}

}  // namespace

std::vector<std::uint32_t> NeighbourList::cell_order(const Particles& particles) const {
  const Lengths l = lengths_for(particles, settings_);
  const std::size_t n = particles.size();
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  if (n == 0 || l.radius == 0.0) return order;
  const Reach g{settings_.support, l.skin, l.cell};
  const double* x = particles.field("position").data.data();
  const double* h = particles.field("h").data.data();
  with_dimension(particles.dimension(), [&]<int D>() { build_list<D>(x, h, n, g, Output{nullptr, &order}); });
  return order;
}

void NeighbourList::build(const Particles& particles) {
  const auto start = std::chrono::steady_clock::now();
  const Lengths l = lengths_for(particles, settings_);
  const std::size_t n = particles.size();
  const int d = particles.dimension();
  const std::vector<double>& x = particles.field("position").data;
  const std::vector<double>& h = particles.field("h").data;
  skin_length_ = l.skin;
  built_radius_ = l.radius;
  cell_size_ = l.cell;
  if (rows_.pages.empty()) rows_.pages.emplace_back();  // of() may look at page 0 of an empty row
  if (n == 0 || built_radius_ == 0.0) {
    // No particle, or none with a support (h = 0 everywhere): no pair is closer than 0.
    rows_.row.assign(n, {});
  } else {
    const Reach g{settings_.support, skin_length_, cell_size_};
    with_dimension(d, [&]<int D>() { build_list<D>(x.data(), h.data(), n, g, Output{&rows_, nullptr}); });
  }
  pairs_ = mark_upper_halves(rows_);

  built_position_.assign(x.begin(), x.begin() + static_cast<std::ptrdiff_t>(n * d));
  built_h_.assign(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(n));
  built_ids_ = particles.id;
  built_dimension_ = d;
  ++builds_;
  build_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

bool NeighbourList::update(const Particles& particles) {
  const std::size_t n = particles.size();
  const int d = particles.dimension();
  if (builds_ == 0 || d != built_dimension_ || n != built_ids_.size() || particles.id != built_ids_) {
    if (!(settings_.patch && patch(particles))) build(particles);
    return true;
  }
  const double* x = particles.field("position").data.data();
  const double* h = particles.field("h").data.data();
  const double support = settings_.support, half_skin = 0.5 * skin_length_;
  const std::int64_t ni = static_cast<std::int64_t>(n);
  int exceeded = 0;
  // Any particle past half the skin (or not a number: then build() reports it).
#pragma omp parallel for if (n >= kMinParallelLoop) reduction(| : exceeded)
  for (std::int64_t i = 0; i < ni; ++i) {
    const double drift = drift_since(x + i * d, built_position_.data() + i * d, d, h[i], built_h_[i], support);
    if (!(drift <= half_skin)) exceeded |= 1;
  }
  if (!exceeded) return false;
  build(particles);
  return true;
}

namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

/// The pairs (k, m) of the new particles m (NeighbourList::patch), m ascending. Every particle is
/// binned in cells of side `cell` (at least the largest listed distance, so the 3^D cells around a
/// new particle hold all its candidates); returns false, for a full build, when the bounding box
/// holds too many cells for a dense grid or the scans would visit more than `budget` particles.
template <int D>
bool query_new(const double* x, const double* h, const double* h_ref, std::size_t n, const std::vector<std::uint32_t>& news,
               double support, double extra, double cell, std::size_t budget,
               std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs) {
  std::array<std::int64_t, 3> extent{1, 1, 1};
  const std::vector<CellIndex> c = cell_coordinates<D>(x, n, cell, extent);
  double box = 1.0;
  for (int a = 0; a < D; ++a) box *= static_cast<double>(extent[a]);
  if (box > 2.0 * static_cast<double>(n) + 64.0) return false;
  DenseGrid grid;
  grid.extent = extent;
  const std::vector<std::uint32_t> binned = bin_dense<D>(c, static_cast<std::size_t>(box), grid);
  // Positions and reference h in binned order, one array per axis, so that a scan reads memory in
  // sequence and its distance tests vectorise (as the build's).
  std::array<std::vector<double>, D> bx;
  for (auto& axis : bx) axis.resize(n);
  std::vector<double> bh(n);
  for (std::size_t b = 0; b < n; ++b) {
    const std::uint32_t k = binned[b];
    for (int a = 0; a < D; ++a) bx[a][b] = x[std::size_t(k) * D + a];
    bh[b] = h_ref[k];
  }

  // The particles the new ones' scans would visit: past `budget` (the last list's entries), a
  // build is quicker (a build's scans are each a particle's own reach, and the larger particles'
  // scans give their pairs to the smaller; here each new particle scans the largest reach).
  std::size_t visits = 0;
  {
    Stencil<D> stencil;
    for (const std::uint32_t m : news) {
      const CellIndex* cm = c.data() + std::size_t(m) * D;
      if (!stencil.holds(cm, 1)) stencil.compute(grid, cm, 1, extent);
      for (const Run run : stencil.runs) visits += run.end - run.begin;
    }
  }
  if (visits > budget) return false;

  const std::int64_t count = static_cast<std::int64_t>(news.size());
  // Per thread, in thread order: `pairs` then lists the new particles in index order (news is
  // ascending and each thread takes a contiguous part of it).
  std::vector<std::vector<std::pair<std::uint32_t, std::uint32_t>>> per_thread(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel if (count >= 256)
  {
    Stencil<D> stencil;
    std::vector<std::pair<std::uint32_t, std::uint32_t>>& gives = per_thread[static_cast<std::size_t>(omp_get_thread_num())];
    // Room for a sixth of the visits (a seventh were kept in the 3D band): growing the vector
    // from empty, through fresh memory each time, made the scans twice as long on this machine.
    gives.reserve(visits / 6 / static_cast<std::size_t>(omp_get_num_threads()));
#pragma omp for schedule(static)
    for (std::int64_t q = 0; q < count; ++q) {
      const std::uint32_t m = news[q];
      const CellIndex* cm = c.data() + std::size_t(m) * D;
      constexpr std::uint32_t kChunk = 64;
      double excess[kChunk], xm[D];
      for (int a = 0; a < D; ++a) xm[a] = x[std::size_t(m) * D + a];
      const double hm = h[m];
      if (!stencil.holds(cm, 1)) stencil.compute(grid, cm, 1, extent);
      for (const Run run : stencil.runs)
        // As the build's scan: the distance tests of a chunk in a pass without a jump, then the
        // kept ones (r^2 - reach^2 < 0).
        for (std::uint32_t start = run.begin; start < run.end; start += kChunk) {
          const std::uint32_t size = std::min(kChunk, run.end - start);
          const double* __restrict px = bx[0].data() + start;
          const double* __restrict py = bx[1].data() + start;
          const double* __restrict pz = bx[D - 1].data() + start;
          const double* __restrict ph = bh.data() + start;
          for (std::uint32_t q = 0; q < size; ++q) {
            const double dx = xm[0] - px[q], dy = xm[1] - py[q], dz = D == 3 ? xm[D - 1] - pz[q] : 0.0;
            const double r2 = D == 3 ? dx * dx + dy * dy + dz * dz : dx * dx + dy * dy;
            const double reach = support * (hm > ph[q] ? hm : ph[q]) + extra;
            excess[q] = r2 - reach * reach;
          }
          for (std::uint32_t q = 0; q < size; ++q)
            if (excess[q] < 0.0 && binned[start + q] != m) gives.emplace_back(binned[start + q], m);
        }
    }
  }
  if (per_thread.size() == 1) {
    pairs = std::move(per_thread[0]);
  } else {
    std::size_t total = 0;
    for (const auto& gives : per_thread) total += gives.size();
    pairs.reserve(total);
    for (auto& gives : per_thread) {
      pairs.insert(pairs.end(), gives.begin(), gives.end());
      gives = {};
    }
  }
  return true;
}

}  // namespace

bool NeighbourList::patch(const Particles& particles) {
  const std::size_t n = particles.size(), n_old = built_ids_.size();
  const int d = particles.dimension();
  if (n == 0 || n_old == 0 || built_radius_ == 0.0 || d != built_dimension_) return false;
  const auto start = std::chrono::steady_clock::now();
  const Lengths l = lengths_for(particles, settings_, false);
  if (l.skin != skin_length_ || l.radius != built_radius_) return false;  // the largest h changed

  // Which particle was which at the last build: a table over the range of ids.
  std::int64_t lo = std::numeric_limits<std::int64_t>::max(), hi = std::numeric_limits<std::int64_t>::min();
  for (const std::vector<std::int64_t>* ids : {static_cast<const std::vector<std::int64_t>*>(&built_ids_), &particles.id})
    for (std::int64_t id : *ids) {
      lo = std::min(lo, id);
      hi = std::max(hi, id);
    }
  if (lo < 0 || static_cast<double>(hi - lo) > 4.0 * static_cast<double>(n + n_old) + 1024.0) return false;
  std::vector<std::uint32_t> old_of(static_cast<std::size_t>(hi - lo) + 1, kNone);
  for (std::size_t o = 0; o < n_old; ++o) old_of[static_cast<std::size_t>(built_ids_[o] - lo)] = static_cast<std::uint32_t>(o);
  std::vector<std::uint32_t> source(n), news;       // each particle's index at the last list; the new ones
  std::vector<std::uint32_t> target(n_old, kNone);  // each old index's particle now (kNone: removed)
  for (std::size_t i = 0; i < n; ++i) {
    source[i] = old_of[static_cast<std::size_t>(particles.id[i] - lo)];
    if (source[i] == kNone)
      news.push_back(static_cast<std::uint32_t>(i));
    else
      target[source[i]] = static_cast<std::uint32_t>(i);
  }
  old_of = {};
  // A reordering with no new particle would map every row and sort it anew: a build costs less
  // (the 3D benchmark scene's reordering at its start: 37 against 85 ms).
  if (news.empty() && !std::is_sorted(source.begin(), source.end())) return false;
  // Past a quarter of new particles a patch saves little (a bound chosen, not measured; the scans'
  // budget in query_new is the measured guard).
  if (news.size() > n / 4) return false;

  const double* x = particles.field("position").data.data();
  const double* h = particles.field("h").data.data();
  const double support = settings_.support, half_skin = 0.5 * skin_length_;
  // The drift of the others since their reference (the rebuild criterion's quantity): a full build
  // when one is due anyway; the largest widens the new particles' search (header: Patch).
  double drift_max = 0.0;
  std::vector<double> h_ref(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t o = source[i];
    if (o == kNone) {
      h_ref[i] = h[i];
      continue;
    }
    const double drift = drift_since(x + i * d, built_position_.data() + std::size_t(o) * d, d, h[i], built_h_[o], support);
    if (!(drift <= half_skin)) return false;
    drift_max = std::max(drift_max, drift);
    h_ref[i] = std::max(h[i], built_h_[o]);
  }

  std::vector<std::pair<std::uint32_t, std::uint32_t>> found;  // (k, new particle m)
  const double extra = skin_length_ + drift_max, cell = built_radius_ + drift_max;
  if (!news.empty()) {
    bool binned = false;
    with_dimension(d, [&]<int D>() { binned = query_new<D>(x, h, h_ref.data(), n, news, support, extra, cell, pairs_, found); });
    if (!binned) return false;
  }
  // Two counting sorts, so that no row needs sorting: the pairs by k (each k's new particles m
  // ascending, as found), then, walking k ascending, each new particle's k into its row.
  std::vector<std::uint32_t> by_k_start(n + 1, 0), by_k(found.size());
  for (const auto& [k, m] : found) ++by_k_start[k + 1];
  for (std::size_t i = 0; i < n; ++i) by_k_start[i + 1] += by_k_start[i];
  std::vector<std::uint32_t> new_index(n, kNone);
  for (std::size_t q = 0; q < news.size(); ++q) new_index[news[q]] = static_cast<std::uint32_t>(q);
  std::vector<std::uint32_t> new_start(news.size() + 1, 0), new_rows(found.size());
  {
    std::vector<std::uint32_t> fill(by_k_start.begin(), by_k_start.end() - 1);
    for (const auto& [k, m] : found) {
      by_k[fill[k]++] = m;
      ++new_start[new_index[m] + 1];
    }
  }
  found = {};
  for (std::size_t q = 0; q < news.size(); ++q) new_start[q + 1] += new_start[q];
  {
    std::vector<std::uint32_t> fill(new_start.begin(), new_start.end() - 1);
    for (std::size_t k = 0; k < n; ++k)
      for (std::uint32_t e = by_k_start[k]; e < by_k_start[k + 1]; ++e) new_rows[fill[new_index[by_k[e]]]++] = static_cast<std::uint32_t>(k);
  }

  // Every row anew: the others' old rows in the new indices, merged with the new particles that
  // found them; the new particles' own rows. An old page is written on again as soon as every row
  // in it has been read: the others keep their order, so the old pages empty about as fast as the
  // new rows fill pages, and a patch holds little more than one list.
  Rows next;
  next.row.assign(n, {});
  std::vector<std::uint32_t> unread(rows_.pages.size(), 0);  // per old page, the rows still to read
  for (std::size_t o = 0; o < n_old; ++o)
    if (target[o] != kNone) ++unread[rows_.row[o].page];
  auto release = [&](std::uint32_t page) { next.pages.push_back(std::move(rows_.pages[page])); };
  for (std::uint32_t page = 0; page < unread.size(); ++page)
    if (unread[page] == 0) release(page);
  std::size_t pool_next = 0;
  {
    PageCursor cursor{next.pages, pool_next};
    std::vector<std::uint32_t> mapped;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint32_t o = source[i];
      if (o == kNone) {
        const std::uint32_t* rb = new_rows.data() + new_start[new_index[i]];
        const std::uint32_t* re = new_rows.data() + new_start[new_index[i] + 1];
        std::uint32_t* out = cursor.room(static_cast<std::size_t>(re - rb));
        std::copy(rb, re, out);
        next.row[i] = {cursor.page, cursor.used, static_cast<std::uint32_t>(re - rb), 0};
        cursor.used += static_cast<std::uint32_t>(re - rb);
        continue;
      }
      // Its old row in the new indices, merged with the new particles that found it.
      const std::uint32_t* gb = by_k.data() + by_k_start[i];
      const std::uint32_t* ge = by_k.data() + by_k_start[i + 1];
      const Row& r = rows_.row[o];
      const std::uint32_t* own = rows_.pages[r.page].data() + r.offset;
      mapped.resize(r.size);
      std::size_t kept = 0;
      for (std::uint32_t k = 0; k < r.size; ++k) {
        mapped[kept] = target[own[k]];
        kept += mapped[kept] != kNone;
      }
      if (--unread[r.page] == 0) release(r.page);
      sort_row(mapped.data(), mapped.data() + kept);  // in index order already unless reordered
      std::uint32_t* out = cursor.room(kept + static_cast<std::size_t>(ge - gb));
      std::uint32_t* end = std::merge(mapped.data(), mapped.data() + kept, gb, ge, out);
      next.row[i] = {cursor.page, cursor.used, static_cast<std::uint32_t>(end - out), 0};
      cursor.used += static_cast<std::uint32_t>(end - out);
    }
  }
  if (next.pages.empty()) next.pages.emplace_back();
  std::swap(rows_, next);

  pairs_ = mark_upper_halves(rows_);
  std::vector<double> position(n * d), h_built(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t o = source[i];
    const double* ref = o == kNone ? x + i * d : built_position_.data() + std::size_t(o) * d;
    std::copy(ref, ref + d, position.data() + i * d);
    h_built[i] = o == kNone ? h[i] : built_h_[o];
  }
  built_position_ = std::move(position);
  built_h_ = std::move(h_built);
  built_ids_ = particles.id;
  ++patches_;
  build_seconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

bool store_in_cell_order(Particles& particles, const NeighbourList& list) {
  const std::vector<std::uint32_t> order = list.cell_order(particles);
  for (std::size_t k = 0; k < order.size(); ++k)
    if (order[k] != k) {
      particles.permute(order);
      return true;
    }
  return false;
}

}  // namespace adaptsph
