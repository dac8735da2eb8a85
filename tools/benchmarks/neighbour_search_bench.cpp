// Neighbour search on lattices: h = 1.2 spacing, support 2 (search radius 2.64 spacings with the
// default skin, ~21 candidates in 2D, ~75 in 3D). items_per_second is particles per second.
//   bench_neighbours --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <adaptsph/neighbours.hpp>

#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>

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

void report(benchmark::State& state, const Particles& p, const NeighbourList& list) {
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(p.size()));
  state.counters["particles"] = static_cast<double>(p.size());
  state.counters["neighbours"] = static_cast<double>(list.pair_count()) / static_cast<double>(p.size());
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
BENCHMARK_CAPTURE(BM_UpdateKeep, 2D, 2)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_UpdateKeep, 3D, 3)->Arg(100000)->Unit(benchmark::kMicrosecond)->UseRealTime();

BENCHMARK_MAIN();
