#!/usr/bin/env bash
# The SDK test: what someone outside the project does to extend AdaptSPH.
#   1. cmake --install the main build into a fresh prefix; check the layout.
#   2. compile every installed framework header on its own against the installed package.
#   3. configure and build plugins/linear_damping against that prefix (find_package(AdaptSPH)).
#   4. with the installed adaptsph: describe the plugin's module, check the plugin deck without
#      and with its [Plugins] path, reject a bad coefficient, run it, and check the physics:
#      with linear damping as the only force every particle's speed is v0 exp(-c t).
#
# usage: out_of_tree.sh CMAKE_COMMAND MAIN_BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER
# The main build must be complete (ctest runs after `make`). WORK_DIR is deleted first and, when
# the test passes, afterwards (set ADAPTSPH_SDK_TEST_KEEP=1 to keep it).
set -u
set -o pipefail

if [ $# -ne 5 ]; then
  echo "usage: $0 CMAKE_COMMAND MAIN_BUILD_DIR SOURCE_DIR WORK_DIR CXX_COMPILER" >&2
  exit 2
fi
CMAKE=$1 BUILD=$2 SRC=$3 WORK=$4 CXX=$5

PREFIX=$WORK/prefix
PLUGIN_SRC=$SRC/plugins/linear_damping
PLUGIN_BUILD=$WORK/plugin-build
LOG=$WORK/log.txt
step=""

fail() {
  echo "FAILED at step '$step': $*" >&2
  if [ -s "$LOG" ]; then
    echo "---- last output ($LOG) ----" >&2
    tail -n 40 "$LOG" >&2
    echo "----" >&2
  fi
  echo "the work directory $WORK is kept for inspection" >&2
  exit 1
}
begin() {
  step=$1
  echo "== $step"
  : >"$LOG"
}
# run CMD...: runs a command with its output in $LOG; fails the test when it fails.
run() {
  echo "\$ $*" >>"$LOG"
  "$@" >>"$LOG" 2>&1 || fail "command failed (exit $?): $*"
}

[ -x "$BUILD/bin/adaptsph" ] || { echo "FAILED: $BUILD/bin/adaptsph does not exist; build the project before running ctest" >&2; exit 1; }

rm -rf "$WORK" || { echo "FAILED: cannot remove $WORK" >&2; exit 1; }
mkdir -p "$WORK/cache" || { echo "FAILED: cannot create $WORK" >&2; exit 1; }
cd "$WORK" || exit 1

# Only the module index in the work directory, no module directories from the environment.
export ADAPTSPH_CACHE_DIR=$WORK/cache
unset ADAPTSPH_MODULE_PATH
unset LD_LIBRARY_PATH
export OMP_NUM_THREADS=${OMP_NUM_THREADS:-2}
# Nothing of the caller's CMake setup may leak into the out-of-tree builds.
unset CMAKE_PREFIX_PATH CMAKE_BUILD_TYPE CMAKE_GENERATOR CXXFLAGS

# ---------------------------------------------------------------------------------------------
begin "install the SDK"
run "$CMAKE" --install "$BUILD" --prefix "$PREFIX"
for f in bin/adaptsph lib/libadaptsph.so include/adaptsph/plugin.hpp include/adaptsph/module.hpp \
         lib/cmake/AdaptSPH/AdaptSPHConfig.cmake lib/cmake/AdaptSPH/AdaptSPHConfigVersion.cmake \
         lib/cmake/AdaptSPH/AdaptSPHTargets.cmake lib/cmake/AdaptSPH/AdaptSPHModule.cmake \
         lib/adaptsph/modules/libadaptsph_conditions.so lib/adaptsph/modules/libadaptsph_geometry.so \
         lib/adaptsph/modules/libadaptsph_integrators.so lib/adaptsph/modules/libadaptsph_output.so; do
  [ -e "$PREFIX/$f" ] || fail "the install has no $f"
done
ADAPTSPH=$PREFIX/bin/adaptsph
# No LD_LIBRARY_PATH: the executable finds libadaptsph.so through its RPATH ($ORIGIN/../lib).
run "$ADAPTSPH" --version
# The built-in modules come from the prefix, not from the build tree.
run "$ADAPTSPH" describe gravity
grep -q "library: $PREFIX/lib/adaptsph/modules/libadaptsph_conditions.so" "$LOG" ||
  fail "'adaptsph describe gravity' does not load condition/gravity from $PREFIX/lib/adaptsph/modules"

# ---------------------------------------------------------------------------------------------
begin "compile each installed header on its own"
mkdir -p "$WORK/headers"
{
  echo "cmake_minimum_required(VERSION 3.20)"
  echo "project(AdaptSPHHeaderCheck LANGUAGES CXX)"
  echo "find_package(AdaptSPH 0.1 REQUIRED)"
  echo "add_library(headers OBJECT"
  for h in "$PREFIX"/include/adaptsph/*.hpp; do
    name=$(basename "$h" .hpp)
    echo "#include <adaptsph/$name.hpp>" >"$WORK/headers/$name.cpp"
    echo "#include <adaptsph/$name.hpp>  // twice: the include guard works" >>"$WORK/headers/$name.cpp"
    echo "  $name.cpp"
  done
  echo ")"
  echo "target_link_libraries(headers PRIVATE AdaptSPH::framework)"
  echo "target_compile_options(headers PRIVATE -Wall -Wextra -Werror)"
} >"$WORK/headers/CMakeLists.txt"
run "$CMAKE" -S "$WORK/headers" -B "$WORK/headers/build" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_CXX_COMPILER="$CXX"
run "$CMAKE" --build "$WORK/headers/build" --parallel 2

# ---------------------------------------------------------------------------------------------
begin "build the plugin against the installed SDK"
run "$CMAKE" -S "$PLUGIN_SRC" -B "$PLUGIN_BUILD" -DCMAKE_PREFIX_PATH="$PREFIX" -DCMAKE_CXX_COMPILER="$CXX"
grep -q "CMake Warning" "$LOG" && fail "configuring the plugin gave a warning"
run "$CMAKE" --build "$PLUGIN_BUILD" --parallel 2
MODULES=$PLUGIN_BUILD/modules
[ -f "$MODULES/liblinear_damping.so" ] || fail "the plugin build made no $MODULES/liblinear_damping.so"

# The deck is copied so that its own relative [Plugins] path (build/modules) points nowhere,
# whatever has been built in the source tree.
cp "$PLUGIN_SRC/damped.deck" "$WORK/damped.deck" || fail "cannot copy damped.deck"
DECK=$WORK/damped.deck

# ---------------------------------------------------------------------------------------------
begin "adaptsph describe linear_damping"
ADAPTSPH_MODULE_PATH=$MODULES run "$ADAPTSPH" describe linear_damping
grep -q "condition/linear_damping" "$LOG" || fail "describe does not name condition/linear_damping"
grep -q "^ *coefficient" "$LOG" || fail "describe does not list the parameter 'coefficient'"
grep -q "1/s" "$LOG" || fail "describe does not give 'coefficient' the unit 1/s"

# ---------------------------------------------------------------------------------------------
begin "adaptsph check without the plugin"
echo "\$ $ADAPTSPH check $DECK" >>"$LOG"
"$ADAPTSPH" check "$DECK" >>"$LOG" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "check without the plugin exited with $rc, expected 1 (bad input)"
grep -q "no condition module 'linear_damping'" "$LOG" || fail "check without the plugin does not say that linear_damping is missing"

# ---------------------------------------------------------------------------------------------
begin "adaptsph check with a coefficient of 0"
echo "\$ $ADAPTSPH check $DECK Plugins/paths=$MODULES Conditions/drag/coefficient=0" >>"$LOG"
"$ADAPTSPH" check "$DECK" "Plugins/paths=$MODULES" "Conditions/drag/coefficient=0" >>"$LOG" 2>&1
rc=$?
[ $rc -eq 1 ] || fail "check with coefficient = 0 exited with $rc, expected 1"
grep -q "'coefficient' = 0 is out of range" "$LOG" || fail "check with coefficient = 0 does not report the range"

# ---------------------------------------------------------------------------------------------
begin "adaptsph check with the plugin"
run "$ADAPTSPH" check "$DECK" "Plugins/paths=$MODULES"

# ---------------------------------------------------------------------------------------------
begin "adaptsph run with the plugin"
run "$ADAPTSPH" run "$DECK" "Plugins/paths=$MODULES"
PVD=$WORK/damped-output/particles.pvd
[ -f "$PVD" ] || fail "the run wrote no $PVD"

# ---------------------------------------------------------------------------------------------
# The vtk output writes each vector array's magnitude range (RangeMin, RangeMax) as plain text
# in the XML header of every .vtp file: the smallest and largest particle speed, no need to
# decompress the zlib-compressed appended data. The deck: v0 = 1 m/s, c = 2 1/s, dt = 1 ms,
# frames every 0.1 s up to 1 s. After n steps leapfrog gives v0 (1 - c dt/2)^2 (1 - c dt)^(n-1),
# below v0 exp(-c t) by about c^2 dt t / 2 = 0.2 % at t = 1 s; the tolerance is 0.5 %. Without
# the damping, or with the wrong sign or the wrong rate, the speed is off by far more.
begin "speed decays as v0 exp(-c t)"
v0=1 c=2 tol=0.005
frames=0
while read -r t file; do
  vtp=$WORK/damped-output/$file
  [ -f "$vtp" ] || fail "$PVD names $file, which does not exist"
  line=$(head -c 4096 "$vtp" | grep -a 'Name="velocity"') || fail "$file has no velocity array"
  vmin=$(sed -n 's/.*RangeMin="\([^"]*\)".*/\1/p' <<<"$line")
  vmax=$(sed -n 's/.*RangeMax="\([^"]*\)".*/\1/p' <<<"$line")
  [ -n "$vmin" ] && [ -n "$vmax" ] || fail "$file: no RangeMin/RangeMax on the velocity array"
  verdict=$(awk -v t="$t" -v lo="$vmin" -v hi="$vmax" -v v0=$v0 -v c=$c -v tol=$tol 'BEGIN {
      want = v0 * exp(-c * t)
      elo = (lo - want) / want; ehi = (hi - want) / want
      bad = (elo < -tol || elo > tol || ehi < -tol || ehi > tol)
      printf "%s t = %.3f s: speed in [%.8f, %.8f], v0 exp(-c t) = %.8f (relative errors %+.2e, %+.2e)\n",
             bad ? "BAD" : "ok ", t, lo, hi, want, elo, ehi }')
  echo "$verdict" | tee -a "$LOG"
  case $verdict in BAD*) fail "the speed at t = $t s is not v0 exp(-c t) within $tol" ;; esac
  frames=$((frames + 1))
done < <(sed -n 's/.*timestep="\([^"]*\)".*file="\([^"]*\)".*/\1 \2/p' "$PVD")
[ $frames -eq 11 ] || fail "$PVD lists $frames frames, expected 11 (t = 0, 0.1, ..., 1 s)"

# ---------------------------------------------------------------------------------------------
step="clean up"
cd / || exit 1
if [ "${ADAPTSPH_SDK_TEST_KEEP:-0}" = 1 ]; then
  echo "passed; $WORK kept (ADAPTSPH_SDK_TEST_KEEP=1)"
else
  rm -rf "$WORK" || { echo "FAILED: cannot remove $WORK" >&2; exit 1; }
  echo "passed"
fi
