#!/usr/bin/env bash
# The 3D benchmark scene (block-3d.deck) at about 10^4, 10^5 and 10^6 particles, the block's lattice
# spacing scaled and its size kept: particle-steps per second, ms per step and bytes per particle
# (the peak resident memory over the particle count, so at 10^4 the process's own ~15 MiB weighs in),
# and the neighbour candidates per particle with the rate per candidate (candidate-steps/s): the
# smaller blocks have more of their particles near a surface, with fewer neighbours, so part of
# their lead per particle-step is less work per particle, not a faster step. The list builds
# during the steps are counted too: the finer blocks rebuild their lists sooner (the 10^6 block
# within 20 steps, the 10^4 block not within 40), so over a few steps the coarsest may not rebuild
# at all; more steps (60) compare them each at its own rate of rebuilds.
#
#   tools/benchmarks/scaling.sh [BENCH] [STEPS] [THREADS]     defaults: build/bin/adaptsph-bench 5 1
set -euo pipefail
bench=${1:-build/bin/adaptsph-bench}
steps=${2:-5}
threads=${3:-1}
printf "%10s %10s %18s %10s %12s %15s %11s %19s %12s\n" particles spacing particle-steps/s ms/step "peak MiB" bytes/particle candidates candidate-steps/s "list builds"
for spacing in 1.077mm 0.5mm 0.2321mm; do
  out=$("$bench" --scene 3d --steps "$steps" --threads "$threads" --repeat 1 "Geometry/block/spacing=$spacing")
  n=$(sed -n 's/^scene 3d: \([0-9]*\) particles.*/\1/p' <<<"$out")
  rate=$(sed -n 's/.*median of 1: \([0-9.e+]*\) particle-steps\/s,.*/\1/p' <<<"$out")
  wall=$(sed -n 's/.*: wall \([0-9.]*\) ms = .*/\1/p' <<<"$out")
  peak=$(sed -n 's/.*peak memory \([0-9.]*\) MiB.*/\1/p' <<<"$out")
  cand=$(sed -n 's/^scene 3d: .* \([0-9.]*\) neighbour candidates per particle/\1/p' <<<"$out")
  builds=$(sed -n 's/^neighbour list builds: \([0-9]*\) and .*/\1/p' <<<"$out")
  printf "%10s %10s %18s %10s %12s %15s %11s %19s %12s\n" "$n" "$spacing" "$rate" "$wall" "$peak" \
    "$(awk -v p="$peak" -v n="$n" 'BEGIN { printf "%.0f", p * 1048576 / n }')" "$cand" \
    "$(awk -v r="$rate" -v c="$cand" 'BEGIN { printf "%.3g", r * c }')" "$builds"
done
