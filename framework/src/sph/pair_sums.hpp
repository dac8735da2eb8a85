#pragma once
// Per-particle sums over the pairs of a neighbour list, each pair evaluated once and added to
// both of its particles (the half list, NeighbourList::upper).
//
// Each thread takes a contiguous block of rows i. What a row adds to particles inside the
// thread's block goes straight into the shared records; what it adds to particles past the block
// (j > i, so never before it) goes into a buffer of the thread's own, combined into the shared
// records after the loop in thread order. So the sums are the same from run to run with the same
// thread count, and do not depend on which far pairs the list holds beyond the ones that add
// something (a restarted run rebuilds its list at other steps and gets the same sums).
#include <adaptsph/kernel.hpp>
#include <adaptsph/neighbours.hpp>
#include <adaptsph/parallel.hpp>

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace adaptsph {

class PairSums {
 public:
  /// Particle i's record after run().
  double* record(std::size_t i) { return records_.data() + i * width_; }

  /// Zeroes n records of `width` doubles, then calls row(i, target) for every i, where target(j) is the record that
  /// particle j's share goes to (j == i or a neighbour j > i); row reads nl.upper(i) itself. The
  /// buffered shares are combined in with combine(double* into, const double* from), which sees
  /// whole records (add, or max for a column of maxima).
  template <class Row, class Combine>
  void run(const NeighbourList& nl, std::size_t n, std::size_t width, Row&& row, Combine&& combine) {
    const std::size_t w = width_ = width;
    records_.assign(n * w, 0.0);
    const int wanted = n >= kMinParallelLoop ? omp_get_max_threads() : 1;
    buffers_.resize(static_cast<std::size_t>(wanted));
    ends_.assign(static_cast<std::size_t>(wanted), 0);
    limits_.assign(static_cast<std::size_t>(wanted), 0);
    int threads = 1;
#pragma omp parallel num_threads(wanted) if (wanted > 1)
    {
#pragma omp single
      threads = omp_get_num_threads();  // the implied barrier publishes it
      const auto t = static_cast<std::size_t>(omp_get_thread_num()), T = static_cast<std::size_t>(threads);
      const std::size_t begin = n * t / T, end = n * (t + 1) / T;
      std::size_t limit = end;  // one past the farthest particle this block reaches
      for (std::size_t i = begin; i < end; ++i) {
        const auto nb = nl.of(i);
        if (!nb.empty()) limit = std::max<std::size_t>(limit, nb.back() + std::size_t(1));
      }
      std::vector<double>& buffer = buffers_[t];
      buffer.assign((limit - end) * w, 0.0);
      ends_[t] = end;
      limits_[t] = limit;
      double* shared = records_.data();
      double* own = buffer.data();
      auto target = [shared, own, end, w](std::size_t j) { return j < end ? shared + j * w : own + (j - end) * w; };
      for (std::size_t i = begin; i < end; ++i) row(i, target);
#pragma omp barrier
      if (T > 1) {
        const auto ni = static_cast<std::int64_t>(n);
#pragma omp for schedule(static)
        for (std::int64_t jj = static_cast<std::int64_t>(ends_[0]); jj < ni; ++jj) {
          const auto j = static_cast<std::size_t>(jj);
          for (std::size_t s = 0; s + 1 < T; ++s)
            if (j >= ends_[s] && j < limits_[s]) combine(shared + j * w, buffers_[s].data() + (j - ends_[s]) * w);
        }
      }
    }
  }

 private:
  std::size_t width_ = 0;
  std::vector<double> records_;
  std::vector<std::vector<double>> buffers_;  ///< per thread: the records of particles [end, limit)
  std::vector<std::size_t> ends_, limits_;
};

/// Calls pair(j, F, dx, r2) for the candidates j of particle i (position xi, smoothing length hi) that lie
/// inside the pair's support, support * h_ij with h_ij = (h_i + h_j) / 2, in list order: F is the kernel
/// gradient over r at h_ij, dx = x_i - x_j (D numbers) and r2 = |dx|^2. Pairs whose F is zero are left out.
/// The candidates are taken in blocks, each in three passes: the distances and which pairs lie inside,
/// without a jump (a far candidate costs no mispredicted branch); the gradients of those inside, whose
/// square roots and table look-ups do not wait for each other; then the pairs' terms. One pass doing
/// all of it pair by pair waits on every pair's square root and look-up in turn (continuity: 1.4 times
/// the time in 3D). Momentum's loop, whose terms per pair are longer, is faster pair by pair.
template <int D, class Pair>
[[gnu::always_inline]] inline void for_each_pair(std::span<const std::uint32_t> candidates, const double* x, const double* h,
                                                 const double* xi, double hi, const Kernel::PairGradient<D>& gradient,
                                                 Pair&& pair) {
  constexpr std::size_t kBlock = 64;
  std::uint32_t index[kBlock];
  double r2s[kBlock], hs[kBlock], qs[kBlock], F[kBlock], dxs[kBlock * D];
  const double inverse_hi = 1.0 / hi, support = gradient.support;
  for (std::size_t start = 0; start < candidates.size(); start += kBlock) {
    const std::size_t stop = std::min(candidates.size(), start + kBlock);
    std::size_t inside = 0;
    for (std::size_t k = start; k < stop; ++k) {
      const std::uint32_t j = candidates[k];
      double r2 = 0.0;
      for (int a = 0; a < D; ++a) {
        const double d = xi[a] - x[std::size_t(j) * D + a];
        dxs[inside * D + a] = d;
        r2 += d * d;
      }
      const double hij = 0.5 * (hi + h[j]), reach = support * hij;
      index[inside] = j;
      r2s[inside] = r2;
      hs[inside] = hij;
      inside += r2 < reach * reach;  // the next candidate overwrites a far one
    }
    // 1 / h_ij is 1 / h_i, bit for bit, where h_j = h_i: no division there. The square roots in a
    // loop of their own, which the compiler vectorises (and, for AVX-512, the look-ups' loop too, by
    // gathers). Together in one loop, with errno kept, neither was (continuity 3D: 28.5 ms, 25.0 split).
    for (std::size_t m = 0; m < inside; ++m) hs[m] = hs[m] == hi ? inverse_hi : 1.0 / hs[m];
    for (std::size_t m = 0; m < inside; ++m) qs[m] = std::sqrt(r2s[m]) * hs[m];
    for (std::size_t m = 0; m < inside; ++m) F[m] = gradient.at(qs[m], hs[m]);
    for (std::size_t m = 0; m < inside; ++m)
      if (F[m] != 0.0) pair(index[m], F[m], dxs + m * D, r2s[m]);
  }
}

}  // namespace adaptsph
