// The stability suite (docs/stability.md): small scenes run at the ends of each axis a user pushes
// (smoothing length, time step, material, impact speed, strain, the scheme's switches, refinement
// depth, degenerate input). Each run is classified by what a user would see:
//   stable   it ran to its end time, finite, its energy within a factor of two of the start
//            (the measured energy error and momentum drift are recorded: the map's numbers);
//   refused  exit 1 before the first step, with a message naming the setting;
//   stopped  exit 2, a diagnosis of the instability, the outputs kept;
//   wrong    anything else: a crash, a non-finite value in the history, the energy more than
//            doubled in a scene that has no energy source, momentum lost in a free body.
// No case may be wrong. The fast tier runs in CI; ADAPTSPH_EXTREMES=long adds the long tier,
// and ADAPTSPH_EXTREMES_CSV=FILE appends one row per case to FILE (tools/plot/stability_map.py
// draws the maps from it).
#include "../support/deck_run.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using adaptsph::testing::DeckRun;
using adaptsph::testing::read_csv;
using adaptsph::testing::Table;

const std::string kDecks = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/";

bool long_tier() {
  const char* e = std::getenv("ADAPTSPH_EXTREMES");
  return e && std::string(e) == "long";
}

// A scene: a deck, the history columns whose sum is its energy, and whether it is a free body
// (no external force: its momentum is conserved to round-off).
struct Scene {
  std::string deck;
  std::vector<std::string> energy;
  bool free = false;
  bool closed = true;  // no energy source: the energy may not grow without bound
};
const Scene kFreeBlock{"extremes/free-block.deck", {"kinetic_energy", "internal_energy"}, true};
const Scene kFreeBlock3D{"extremes/free-block-3d.deck", {"kinetic_energy", "internal_energy"}, true};
const Scene kRod{"extremes/rod-impact.deck", {"kinetic_energy", "internal_energy", "Contact/wall/potential_energy"}};
const Scene kBimaterial{"extremes/bimaterial.deck", {"kinetic_energy", "internal_energy"}, true};
const Scene kSplit3D{"extremes/split-block-3d.deck", {"kinetic_energy", "internal_energy"}, true};
const Scene kBand{"extremes/refined-band.deck", {"kinetic_energy", "internal_energy"}, true};
// The tensile strip is driven by its grips, which do work: only finiteness and the speed guard count.
const Scene kStrip{"tensile/tensile.deck", {}, false, false};

enum class Outcome { stable, refused, stopped, wrong };
const char* name(Outcome o) {
  switch (o) {
    case Outcome::stable: return "stable";
    case Outcome::refused: return "refused";
    case Outcome::stopped: return "stopped";
    case Outcome::wrong: return "wrong";
  }
  return "?";
}

struct Case {
  std::string label;  // what is at its end, as the map shows it
  const Scene* scene;
  std::string args;
  bool long_only = false;
  std::optional<Outcome> expect = {};  // when the outcome itself is the point
};

struct Result {
  Outcome outcome = Outcome::wrong;
  std::string note;
  double energy_error = NAN, momentum_error = NAN, angular_error = NAN;
  double steps = NAN, seconds = 0;
};

// The first line of `log` that contains `what`, without it and the lines' indentation.
std::string line_with(const std::string& log, const std::string& what) {
  std::size_t at = log.find(what);
  if (at == std::string::npos) return "";
  std::size_t begin = log.rfind('\n', at);
  begin = begin == std::string::npos ? 0 : begin + 1;
  std::size_t end = log.find('\n', at);
  return log.substr(begin, end == std::string::npos ? std::string::npos : end - begin);
}

Result classify(const Case& c, const DeckRun& r) {
  Result res;
  res.seconds = r.seconds;
  if (r.status == 1) {
    res.outcome = Outcome::refused;
    res.note = line_with(r.log, "error:");
    return res;
  }
  if (r.status == 2) {
    res.outcome = Outcome::stopped;
    res.note = line_with(r.log, "the run stopped");
  } else if (r.status != 0) {
    res.note = "exit " + std::to_string(r.status) + ": " + r.log.substr(r.log.size() > 300 ? r.log.size() - 300 : 0);
    return res;  // wrong: a crash
  }
  const fs::path history = r.out / "history.csv";
  if (!fs::exists(history)) {
    if (res.outcome != Outcome::stopped) res.note = "no history written";
    return res;
  }
  const Table h = read_csv(history);
  if (h.rows.empty()) return res;
  res.steps = h.at(h.rows.size() - 1, "step");
  if (res.outcome == Outcome::stopped) return res;  // its last row is the state that failed
  for (const auto& row : h.rows)
    for (double x : row)
      if (!std::isfinite(x)) {
        res.outcome = Outcome::wrong;
        res.note = "a non-finite value in the history";
        return res;
      }
  auto energy = [&](std::size_t i) {
    double e = 0;
    for (const auto& col : c.scene->energy) e += h.at(i, col);
    return e;
  };
  if (!c.scene->energy.empty()) {
    const double e0 = energy(0);
    double worst = 0, largest = e0;
    for (std::size_t i = 0; i < h.rows.size(); ++i) {
      worst = std::max(worst, std::abs(energy(i) / e0 - 1));
      largest = std::max(largest, energy(i));
    }
    res.energy_error = worst;
    if (c.scene->closed && largest > 2 * e0 && res.outcome != Outcome::stopped) {
      res.outcome = Outcome::wrong;
      char buf[96];
      std::snprintf(buf, sizeof buf, "the energy grew to %.3g E0 without a source", largest / e0);
      res.note = buf;
      return res;
    }
  }
  if (c.scene->free) {
    // Momentum against the momentum scale sqrt(2 M K0); angular momentum relative to its start.
    const bool three = h.has("momentum_z");
    const double scale = std::sqrt(2 * h.at(0, "mass") * h.at(0, "kinetic_energy"));
    const std::string lz = three ? "angular_momentum_x" : "angular_momentum_z";
    double dp = 0, dl = 0, l0 = 0;
    for (const char* a : {"angular_momentum_x", "angular_momentum_y", "angular_momentum_z"})
      if (h.has(a)) l0 = std::max(l0, std::abs(h.at(0, a)));
    for (std::size_t i = 0; i < h.rows.size(); ++i) {
      double p2 = 0, l = 0;
      for (const char* a : {"momentum_x", "momentum_y", "momentum_z"})
        if (h.has(a)) p2 += std::pow(h.at(i, a) - h.at(0, a), 2);
      for (const char* a : {"angular_momentum_x", "angular_momentum_y", "angular_momentum_z"})
        if (h.has(a)) l = std::max(l, std::abs(h.at(i, a) - h.at(0, a)));
      dp = std::max(dp, std::sqrt(p2) / scale);
      dl = std::max(dl, l);
    }
    res.momentum_error = dp;
    res.angular_error = l0 > 0 ? dl / l0 : dl;
    if (dp > 1e-9 && res.outcome != Outcome::stopped) {
      res.outcome = Outcome::wrong;
      res.note = "a free body's momentum changed by " + std::to_string(dp) + " of its scale";
      return res;
    }
  }
  if (res.outcome != Outcome::stopped) res.outcome = Outcome::stable;
  return res;
}

void append_csv(const std::string& axis, const Case& c, const Result& r) {
  const char* file = std::getenv("ADAPTSPH_EXTREMES_CSV");
  if (!file) return;
  const bool fresh = !fs::exists(file);
  std::ofstream out(file, std::ios::app);
  if (fresh) out << "axis,case,deck,args,outcome,energy_error,momentum_error,angular_momentum_error,steps,wall_s,note\n";
  auto quoted = [](std::string s) {
    for (auto& ch : s)
      if (ch == '"') ch = '\'';
    return "\"" + s + "\"";
  };
  out << axis << "," << quoted(c.label) << "," << c.scene->deck << "," << quoted(c.args) << "," << name(r.outcome) << ","
      << r.energy_error << "," << r.momentum_error << "," << r.angular_error << "," << r.steps << "," << r.seconds << ","
      << quoted(r.note) << "\n";
}

// Runs an axis's cases (the long ones only in the long tier), prints its table, and checks that no
// case is wrong and that each expected outcome is the one seen.
void run_axis(const std::string& axis, const std::vector<Case>& cases) {
  int counts[4] = {0, 0, 0, 0};
  std::printf("[ extremes ] %s\n", axis.c_str());
  std::printf("[ extremes ] %-34s %-8s %-10s %-10s %-10s %s\n", "case", "outcome", "energy", "momentum", "ang. mom.", "note");
  int k = 0;
  for (const Case& c : cases) {
    if (c.long_only && !long_tier()) continue;
    const DeckRun r =
        adaptsph::testing::run_deck(kDecks + c.scene->deck, "extremes-" + axis + "-" + std::to_string(k++), c.args);
    const Result res = classify(c, r);
    ++counts[static_cast<int>(res.outcome)];
    std::printf("[ extremes ] %-34s %-8s %-10.2e %-10.2e %-10.2e %s\n", c.label.c_str(), name(res.outcome),
                res.energy_error, res.momentum_error, res.angular_error, res.note.substr(0, 160).c_str());
    append_csv(axis, c, res);
    EXPECT_NE(res.outcome, Outcome::wrong) << c.label << " (" << c.scene->deck << " " << c.args << "): " << res.note;
    if (c.expect) {
      EXPECT_EQ(name(res.outcome), std::string(name(*c.expect))) << c.label << ": " << res.note;
    }
    fs::remove_all(r.out);
  }
  std::printf("[ extremes ] %s: %d stable, %d refused, %d stopped, %d wrong\n", axis.c_str(), counts[0], counts[1],
              counts[2], counts[3]);
}

// Smoothing length against spacing, for each kernel, on the free block: the energy error is the
// leapfrog's (second order) and the momentum the pair loops' round-off at every h / dx.
TEST(Extremes, SmoothingLengthForEachKernel) {
  std::vector<Case> cases;
  for (const char* kernel : {"cubic_spline", "wendland_c2", "wendland_c4", "gaussian"})
    for (const char* h : {"0.8", "1.0", "1.2", "1.5", "2.0", "2.5"}) {
      const bool fast = std::string(h) == "0.8" || std::string(h) == "1.0" || std::string(h) == "2.5";
      cases.push_back({std::string(kernel) + " h/dx=" + h, &kFreeBlock, std::string("Kernel/type=") + kernel + " hfac=" + h,
                       !fast});
    }
  for (const char* h : {"1.0", "1.5", "2.5"})
    cases.push_back({std::string("3D wendland_c2 h/dx=") + h, &kFreeBlock3D, std::string("Kernel/type=wendland_c2 hfac=") + h,
                     std::string(h) != "1.0"});
  run_axis("smoothing_length", cases);
}

// The map (long tier): every kernel over h / dx and the CFL factor, on the free block (the
// conservative scene: its energy error is the measure) and on the plastic tensile strip to 30 %
// (driven: its outcome is the measure).
TEST(Extremes, MapOverSmoothingLengthAndTimeStep) {
  std::vector<Case> cases;
  for (const char* kernel : {"cubic_spline", "wendland_c2", "wendland_c4", "gaussian"})
    for (const char* h : {"1.0", "1.2", "1.5", "2.0", "2.5"})
      for (const char* cfl : {"0.1", "0.3", "0.6", "1"}) {
        const std::string set = std::string("Kernel/type=") + kernel + " hfac=" + h + " SPH/cfl=" + cfl;
        cases.push_back({std::string(kernel) + " h/dx=" + h + " cfl=" + cfl, &kFreeBlock, set, true});
        cases.push_back({std::string("strip ") + kernel + " h/dx=" + h + " cfl=" + cfl, &kStrip,
                         set + " L=10mm H=4mm grip=1mm dx=0.5mm adaptive=0 strain_end=0.3 Outputs/vtk/enable=false", true});
      }
  run_axis("map", cases);
}

// The time step: the CFL factor up to its admissible end (1) and past it (refused), on the free
// block and the rod impact.
TEST(Extremes, TimeStepFactor) {
  std::vector<Case> cases;
  for (const char* cfl : {"0.05", "0.1", "0.3", "0.6", "1"})
    cases.push_back({std::string("free block cfl=") + cfl, &kFreeBlock, std::string("SPH/cfl=") + cfl,
                     std::string(cfl) == "0.05" || std::string(cfl) == "0.6"});
  cases.push_back({"free block cfl=1.5", &kFreeBlock, "SPH/cfl=1.5", false, Outcome::refused});
  for (const char* cfl : {"0.3", "1"})
    cases.push_back({std::string("rod 100 m/s cfl=") + cfl, &kRod, std::string("v=100m/s SPH/cfl=") + cfl + " Contact/wall/time_step_factor=1",
                     std::string(cfl) == "0.3"});
  run_axis("time_step", cases);
}

// Materials: Poisson's ratio to 0.499 (the bulk modulus, and with it the sound speed, grows
// without bound) and Young's modulus from rubber to carbide.
TEST(Extremes, Material) {
  std::vector<Case> cases;
  for (const char* nu : {"0", "0.3", "0.45", "0.49", "0.499"})
    cases.push_back({std::string("nu=") + nu, &kFreeBlock, std::string("nu=") + nu, std::string(nu) == "0.3" || std::string(nu) == "0.45"});
  // Rubber spun at 2000 rad/s is stretched by a third (rho omega^2 r^2 / E = 0.34). With eq. 3's pair
  // term the tensile instability threw particles off until the speed guard stopped the run; with the
  // density-weighted term it holds (3 % energy error). Artificial stress, meant against that
  // instability, makes it worse: particles are thrown off and the guard stops the run.
  cases.push_back({"E=1MPa", &kFreeBlock, "E=1MPa"});
  cases.push_back({"E=1MPa, paper's eq. 3", &kFreeBlock, "E=1MPa SPH/momentum_form=paper", true});
  cases.push_back({"E=1MPa, artificial stress 0.3", &kFreeBlock, "E=1MPa SPH/artificial_stress=0.3"});
  cases.push_back({"E=1MPa, spin 20 rad/s", &kFreeBlock, "E=1MPa omega=20rad/s 'stretch=5 1/s'"});
  cases.push_back({"E=600GPa", &kFreeBlock, "E=600GPa"});
  cases.push_back({"nu=0.5", &kFreeBlock, "nu=0.5", false, Outcome::refused});
  // Two blocks of density ratio 1:contrast colliding through the pair forces. With eq. 3's
  // sigma / rho^2 form (momentum_form = paper) the pair forces' work is not the stress power across
  // the interface: 10 % energy gained at 1:2, a blow-up at 1:10, 310 E0 at 1:100; it is refused above 1:3.
  for (const char* contrast : {"0.1", "1", "2", "10", "100"}) {
    const std::string k = contrast;
    const bool refused = k == "10" || k == "100" || k == "0.1";
    cases.push_back({"density 1:" + k, &kBimaterial, "contrast=" + k, k == "2" || k == "0.1"});
    cases.push_back({"density 1:" + k + ", paper's eq. 3", &kBimaterial, "contrast=" + k + " SPH/momentum_form=paper",
                     k != "100", refused ? std::optional<Outcome>(Outcome::refused) : std::nullopt});
  }
  run_axis("material", cases);
}

// Impact speed from 1 m/s to 5 km/s on the rod, with the default scheme and with each switch.
TEST(Extremes, ImpactSpeed) {
  std::vector<Case> cases;
  for (const char* v : {"1", "10", "100", "300", "1000", "3000", "5000"}) {
    const std::string s = v;
    const bool fast = s == "1" || s == "100" || s == "1000" || s == "5000";
    cases.push_back({"rod v=" + s + " m/s", &kRod, "v=" + s + "m/s", !fast});
  }
  // A plate impact: a plate 12 mm wide and 2 mm thick, struck flat, in uniaxial strain at first.
  for (const char* v : {"100", "1000", "5000"}) {
    const std::string s = v;
    cases.push_back({"plate v=" + s + " m/s", &kRod, "W=12mm L=2mm v=" + s + "m/s", s != "1000"});
  }
  // A contact a hundred times too soft lets the rod through the wall: the contact says so.
  cases.push_back({"rod 1000 m/s, contact too soft", &kRod, "v=1000m/s psi_scale=0.01", false, Outcome::stopped});
  run_axis("impact_speed", cases);
}

// The scheme's switches, each off and on, in the rod impact at 1 km/s (the hardest test of them)
// and on the free block.
TEST(Extremes, Switches) {
  std::vector<Case> cases;
  const std::vector<std::pair<std::string, std::string>> switches = {
      {"no viscosity", "SPH/viscosity_alpha=0 SPH/viscosity_beta=0"},
      {"artificial stress 0.3", "SPH/artificial_stress=0.3"},
      {"hourglass control 0.3", "SPH/hourglass_control=0.3"},
      {"momentum correction", "SPH/momentum_correction=true"},
      {"no gradient correction", "SPH/gradient_correction=false"},
  };
  for (const auto& [label, args] : switches) {
    cases.push_back({"rod 1000 m/s, " + label, &kRod, "v=1000m/s " + args});
    cases.push_back({"free block, " + label, &kFreeBlock, args, true});
  }
  // Without viscosity a 5 km/s impact rings up until the speed guard stops it.
  cases.push_back({"rod 5000 m/s, no viscosity", &kRod, "v=5000m/s SPH/viscosity_alpha=0 SPH/viscosity_beta=0", false,
                   Outcome::stopped});
  run_axis("switches", cases);
}

// Tension to 100 % and compression to 90 % engineering strain of the tensile strip (plastic),
// uniform (adaptive=0) and adaptive, on a short strip.
TEST(Extremes, LargeStrain) {
  const std::string strip = "L=10mm H=4mm grip=1mm dx=0.5mm Outputs/vtk/enable=false ";
  std::vector<Case> cases = {
      {"tension to 100 %, uniform", &kStrip, strip + "adaptive=0 strain_end=1"},
      {"tension to 100 %, adaptive", &kStrip, strip + "adaptive=1 strain_end=1", true},
      {"compression to 90 %, uniform", &kStrip, strip + "adaptive=0 strain_end=-0.9 v0=-30m/s"},
      {"compression to 90 %, adaptive", &kStrip, strip + "adaptive=1 strain_end=-0.9 v0=-30m/s", true},
  };
  run_axis("large_strain", cases);
}

// Refinement to 1-4 levels in a band the block translates through, coarsened behind it: mass,
// momentum and energy are kept to round-off through every split and merge.
TEST(Extremes, RefinementLevels) {
  std::vector<Case> cases;
  for (int levels = 1; levels <= 4; ++levels)
    // Deeper levels on a coarser lattice (50 particles): 4 levels make 256 children of each parent.
    cases.push_back({"levels=" + std::to_string(levels), &kBand,
                     "levels=" + std::to_string(levels) + (levels > 2 ? " dx=1mm" : ""), levels > 2});
  run_axis("refinement_levels", cases);
}

// Each 2D split pattern at the ends of its (eps, alpha) range, on the spinning, stretching block
// (stressed, so a pattern's density disturbance shows in the energy) split wherever it enters the
// band: eps from 0.1 to 1.9 (the support is 2 h), alpha from 0.3 to 1.5 (the schema's end). Where the
// optimised masses come out non-positive the pattern is refused at start-up.
TEST(Extremes, SplitPatternsAtTheirEnds) {
  std::vector<Case> cases;
  const std::string spin = "omega=2000rad/s 'stretch=500 1/s' v=200m/s x_band=2mm band=20mm ";
  for (const char* pattern : {"cubical", "triangular", "hexagonal", "hexagonal centre"})
    for (const char* eps : {"0.1", "1.9"})
      for (const char* alpha : {"0.3", "1.5"}) {
        std::string type = pattern, centre = "false";
        if (type == "hexagonal centre") type = "hexagonal", centre = "true";
        const bool fast = type == "cubical" || (centre == "true" && std::string(eps) == "1.9");
        cases.push_back({std::string(pattern) + " eps=" + eps + " alpha=" + alpha, &kBand,
                         spin + "Refinement/Pattern/type=" + type + " Refinement/Pattern/centre=" + centre +
                             " Refinement/Pattern/dispersion=" + eps + " Refinement/Pattern/smoothing_length_ratio=" + alpha,
                         !fast});
      }
  run_axis("split_patterns", cases);
}

// The 3D patterns at the same ends, splitting the whole 3D free block at its first step.
TEST(Extremes, SplitPatterns3DAtTheirEnds) {
  std::vector<Case> cases;
  for (const char* pattern : {"cubical", "octahedral", "tetrahedral", "octahedral centre"})
    for (const char* eps : {"0.1", "1.9"})
      for (const char* alpha : {"0.3", "1.5"}) {
        std::string type = pattern, centre = "false";
        if (type == "octahedral centre") type = "octahedral", centre = "true";
        const bool fast = type == "octahedral" && centre == "false" && std::string(eps) == "1.9";
        cases.push_back({std::string("3D ") + pattern + " eps=" + eps + " alpha=" + alpha, &kSplit3D,
                         "pattern=" + type + " centre=" + centre + " eps=" + eps + " alpha=" + alpha, !fast});
      }
  run_axis("split_patterns_3d", cases);
}

// Degenerate input: one particle, a particle with no neighbour, a condition on an empty region, a
// body that leaves far behind where it started, and a long run of a small body (energy drift).
TEST(Extremes, DegenerateInput) {
  const std::string lone =
      "Geometry/lone/type=box 'Geometry/lone/origin=30mm, 0' 'Geometry/lone/size=0.5mm, 0.5mm' "
      "Geometry/lone/spacing=0.5mm Geometry/lone/density=2700kg/m^3 Geometry/lone/smoothing_length_factor=1.5";
  std::vector<Case> cases = {
      {"one particle", &kFreeBlock, "W=0.5mm H=0.5mm", false, Outcome::refused},
      {"a particle with no neighbour", &kFreeBlock, lone},
      {"a condition on an empty region", &kFreeBlock,
       "Conditions/held/type=fixed 'Conditions/held/region=x < -1'", false, Outcome::refused},
      {"a body travelling 100 lengths", &kFreeBlock, "v=20000m/s omega=0 stretch=0 cycles=20 dx=1mm"},
      {"1e5 steps of a small body", &kFreeBlock, "dx=1mm cycles=1e9 Problem/max_steps=100000 omega=200rad/s 'stretch=50 1/s'"},
      {"1e6 steps of a small body", &kFreeBlock, "dx=1mm cycles=1e9 Problem/max_steps=1000000 omega=200rad/s 'stretch=50 1/s'",
       true},
  };
  run_axis("degenerate", cases);
}

// What the guards say: a runaway particle (here a speed limit below the block's own rim speed of
// 11.5 m/s), a particle going through the wall, and a runaway child stop the run with exit 2,
// naming the particle, the limit or the body and what to change, and the history written so far is
// kept.
TEST(Extremes, GuardsNameWhatStoppedTheRun) {
  const DeckRun fast = adaptsph::testing::run_deck(kDecks + kFreeBlock.deck, "extremes-speed", "Problem/speed_limit=5m/s");
  EXPECT_EQ(fast.status, 2) << fast.log;
  EXPECT_NE(fast.log.find("faster than the speed limit 5 m/s ([Problem] speed_limit)"), std::string::npos) << fast.log;
  EXPECT_NE(fast.log.find("particle id"), std::string::npos) << fast.log;
  EXPECT_TRUE(fs::exists(fast.out / "history.csv"));
  const DeckRun through = adaptsph::testing::run_deck(kDecks + kRod.deck, "extremes-through", "v=1000m/s psi_scale=0.01");
  EXPECT_EQ(through.status, 2) << through.log;
  EXPECT_NE(through.log.find("is going through body 'wall'"), std::string::npos) << through.log;
  EXPECT_NE(through.log.find("raise psi"), std::string::npos) << through.log;
  EXPECT_TRUE(fs::exists(through.out / "history.csv"));
  // A child that blows up is named as one, with the pattern setting that usually causes it.
  const DeckRun child = adaptsph::testing::run_deck(kDecks + kSplit3D.deck, "extremes-child",
                                                    "pattern=cubical eps=1.9 alpha=0.3");
  EXPECT_EQ(child.status, 2) << child.log;
  EXPECT_NE(child.log.find("a child of refinement level 1"), std::string::npos) << child.log;
  EXPECT_NE(child.log.find("smoothing_length_ratio"), std::string::npos) << child.log;
  fs::remove_all(fast.out);
  fs::remove_all(through.out);
  fs::remove_all(child.out);
}

}  // namespace
