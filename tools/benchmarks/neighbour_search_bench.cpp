// Neighbour search on lattices: h = 1.2 spacing, support 2 (search radius 2.64 spacings with the
// default skin, ~21 candidates in 2D, ~75 in 3D). items_per_second is particles per second.
// BM_BuildCellOrder: the same lattices stored in cell order first (NeighbourList::cell_order).
// BM_BuildMerged: the same lattices after 2x2 (2D) / 2x2x2 (3D) blocks, chosen at random, were
// each replaced by one particle at their centre with twice the h, until a given per mille of the
// particles are such merged ones (0: the plain lattice).
//   bench_neighbours --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <adaptsph/neighbours.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace adaptsph;

namespace {

/// A square (2D) or cubic (3D) lattice of about n particles, spacing 1, h = 1.2.
Particles lattice(int d, std::int64_t n) {
  const auto side = static_cast<std::int64_t>(std::llround(std::pow(static_cast<double>(n), 1.0 / d)));
  Particles p(d);
  const std::size_t count = static_cast<std::size_t>(d == 2 ? side * side : side * side * side);
  p.append(count);
  auto& x = p.field("position").data;
  std::size_t i = 0;
  for (std::int64_t a = 0; a < side; ++a)
    for (std::int64_t b = 0; b < side; ++b)
      for (std::int64_t c = 0; c < (d == 3 ? side : 1); ++c, ++i) {
        x[i * d + 0] = static_cast<double>(a);
        x[i * d + 1] = static_cast<double>(b);
        if (d == 3) x[i * d + 2] = static_cast<double>(c);
      }
  for (double& h : p.field("h").data) h = 1.2;
  return p;
}

/// The lattice of about n particles with random 2^d blocks merged until `per_mille` of the
/// particles are merged ones (each at its block's centre, h doubled).
Particles merged_lattice(int d, std::int64_t n, int per_mille) {
  Particles p = lattice(d, n);
  if (per_mille == 0) return p;
  const auto side = static_cast<std::int64_t>(std::llround(std::pow(static_cast<double>(n), 1.0 / d)));
  const std::int64_t blocks_per_axis = side / 2;
  std::int64_t blocks = blocks_per_axis * blocks_per_axis * (d == 3 ? blocks_per_axis : 1);
  // m merges leave N - (2^d - 1) m particles, m of them merged: m = f N / (1 + f (2^d - 1)).
  const double f = per_mille / 1000.0, big = static_cast<double>(p.size());
  const auto merges = static_cast<std::int64_t>(std::llround(f * big / (1.0 + f * ((1 << d) - 1))));
  std::vector<std::int64_t> order(static_cast<std::size_t>(blocks));
  for (std::int64_t b = 0; b < blocks; ++b) order[b] = b;
  std::shuffle(order.begin(), order.end(), std::mt19937_64(3));
  std::vector<char> drop(p.size(), 0);
  auto& x = p.field("position").data;
  auto& h = p.field("h").data;
  auto index = [&](std::int64_t a, std::int64_t b, std::int64_t c) {  // lattice() fills z fastest
    return static_cast<std::size_t>(d == 3 ? (a * side + b) * side + c : a * side + b);
  };
  for (std::int64_t m = 0; m < merges; ++m) {
    const std::int64_t blk = order[m];
    const std::int64_t a = 2 * (blk % blocks_per_axis), b = 2 * (blk / blocks_per_axis % blocks_per_axis),
                       c = d == 3 ? 2 * (blk / (blocks_per_axis * blocks_per_axis)) : 0;
    const std::size_t keep = index(a, b, c);
    for (std::int64_t da = 0; da < 2; ++da)
      for (std::int64_t db = 0; db < 2; ++db)
        for (std::int64_t dc = 0; dc < (d == 3 ? 2 : 1); ++dc)
          if (da || db || dc) drop[index(a + da, b + db, c + dc)] = 1;
    for (int axis = 0; axis < d; ++axis) x[keep * d + axis] += 0.5;
    h[keep] *= 2.0;
  }
  p.remove(drop);
  return p;
}

void report(benchmark::State& state, const Particles& p, const NeighbourList& list) {
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
  state.counters["particles"] = static_cast<double>(p.size());
  state.counters["neighbours"] = static_cast<double>(list.pair_count()) / static_cast<double>(p.size());
  state.counters["cell"] = list.cell_size();
}

void BM_Build(benchmark::State& state, int d) {
  Particles p = lattice(d, state.range(0));
  NeighbourList list;
  for (auto _ : state) {
    list.build(p);
    benchmark::DoNotOptimize(list.pair_count());
  }
  report(state, p, list);
}

/// The same lattice stored in cell order first, as refinement and coarsening leave the particles:
/// each row is found in index order, so there is nothing to sort.
void BM_BuildCellOrder(benchmark::State& state, int d) {
  Particles p = lattice(d, state.range(0));
  NeighbourList list;
  store_in_cell_order(p, list);
  for (auto _ : state) {
    list.build(p);
    benchmark::DoNotOptimize(list.pair_count());
  }
  report(state, p, list);
}

void BM_BuildMerged(benchmark::State& state, int d) {
  Particles p = merged_lattice(d, state.range(0), static_cast<int>(state.range(1)));
  NeighbourList list;
  for (auto _ : state) {
    list.build(p);
    benchmark::DoNotOptimize(list.pair_count());
  }
  report(state, p, list);
}

/// update() when no rebuild is due: the particles jitter by less than half the skin.
void BM_UpdateKeep(benchmark::State& state, int d) {
  Particles p = lattice(d, state.range(0));
  NeighbourList list;
  list.build(p);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (double& x : p.field("position").data) x += u(rng) * list.skin_length() / std::sqrt(d);
  for (auto _ : state) {
    bool rebuilt = list.update(p);
    benchmark::DoNotOptimize(rebuilt);
  }
  if (list.builds() != 1) state.SkipWithError("update() rebuilt");
  report(state, p, list);
}

}  // namespace

BENCHMARK_CAPTURE(BM_Build, 2D, 2)->Arg(10000)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_Build, 3D, 3)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildCellOrder, 2D, 2)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildCellOrder, 3D, 3)->Arg(100000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildMerged, 2D, 2)->Args({100000, 0})->Args({100000, 10})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_BuildMerged, 3D, 3)->Args({100000, 0})->Args({100000, 10})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_UpdateKeep, 2D, 2)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_UpdateKeep, 3D, 3)->Arg(100000)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
