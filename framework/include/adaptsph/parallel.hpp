#pragma once
// OpenMP conventions shared by all modules.
#include <cstddef>

namespace adaptsph {

/// Loops over fewer items than this run on one thread: waking a thread team costs more than the
/// work (use as `#pragma omp parallel for if (n >= kMinParallelLoop)`).
inline constexpr std::size_t kMinParallelLoop = 4096;

}  // namespace adaptsph
