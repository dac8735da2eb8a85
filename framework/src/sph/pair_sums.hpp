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
#include <adaptsph/neighbours.hpp>
#include <adaptsph/parallel.hpp>

#include <omp.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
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

}  // namespace adaptsph
