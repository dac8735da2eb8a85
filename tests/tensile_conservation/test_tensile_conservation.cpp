// The paper's modified tensile test (Sect. 4.1, Figs. 5 and 6), decks/tensile-conservation/: a
// specimen of 500 particles translating through a refinement band and a coarsening plane, run as
// a user runs it, once with family-based and once with neighbour-based coarsening.
//   - Mass and momentum are conserved to round-off through refinement and coarsening; kinetic
//     energy through refinement to round-off (children copy their parent's velocity) and through
//     coarsening up to the energy of the merged particles' velocity spread (reported).
//   - plot_families.py writes the kinetic energy of three original particles, their children and
//     the merged particles (Fig. 5b): each stays at its initial value.
//   - The final gauge particles against the original lattice, translated by the grips'
//     displacement: family-based coarsening gives it back to 1e-6 of the spacing; neighbour-based
//     merges particles of different families and leaves them about half a spacing off (Fig. 6).
//     The tolerance for the family run is small but not round-off: while refined, the children
//     feel the density disturbance of the split and move relative to each other (measured: about
//     2e-11 of the spacing, as the strip translates without strain). At least ten times closer
//     than neighbour-based is required, as the paper's figure shows.
#include "../support/deck_run.hpp"

#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <regex>

using namespace adaptsph::testing;
namespace fs = std::filesystem;

namespace {

const std::string kDir = std::string(ADAPTSPH_SOURCE_DIR) + "/decks/tensile-conservation/";
constexpr double kSpacing = 1.25e-3;

const DeckRun& run(const std::string& strategy) {
  static std::map<std::string, DeckRun> runs;
  auto it = runs.find(strategy);
  if (it == runs.end()) it = runs.emplace(strategy, run_deck(kDir + "tensile-conservation.deck", strategy, "Coarsening/Strategy/type=" + strategy)).first;
  return it->second;
}

fs::path last_output(const fs::path& out) {
  std::ifstream in(out / "particles.pvd");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::smatch m;
  std::string last;
  for (auto it = text.cbegin(); std::regex_search(it, text.cend(), m, std::regex("file=\"([^\"]+)\"")); it = m.suffix().first)
    last = m[1];
  return out / last;
}

struct LatticeDeviation {
  std::size_t gauge_particles = 0;
  double max = 0, mean = 0;  ///< distance to the nearest translated lattice site / spacing
};

LatticeDeviation lattice_deviation(const fs::path& out) {
  Table t = read_csv(out / "history.csv");
  const double shift = t.column("Conditions/left/displacement_x").back();
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(last_output(out).c_str());
  reader->Update();
  vtkPolyData* d = reader->GetOutput();
  vtkDataArray* group = d->GetPointData()->GetArray("group");
  LatticeDeviation dev;
  for (vtkIdType i = 0; i < d->GetNumberOfPoints(); ++i) {
    if (group->GetTuple1(i) != 1) continue;  // the gauge: geometry blocks are groups in deck order
    double x[3];
    d->GetPoint(i, x);
    const double u = (x[0] - shift) / kSpacing - 0.5, w = x[1] / kSpacing - 0.5;
    const double e = std::hypot(u - std::round(u), w - std::round(w));
    dev.max = std::max(dev.max, e);
    dev.mean += e;
    ++dev.gauge_particles;
  }
  dev.mean /= static_cast<double>(dev.gauge_particles);
  return dev;
}

double drift(const std::vector<double>& v) {
  double worst = 0.0;
  for (double x : v) worst = std::max(worst, std::abs(x - v.front()) / std::abs(v.front()));
  return worst;
}

void mass_momentum_and_kinetic_energy_through_refinement_and_coarsening() {
  for (const std::string strategy : {"family", "neighbour"}) {
    const DeckRun& r = run(strategy);
    ASSERT_EQ(r.status, 0) << r.log;
    Table t = read_csv(r.out / "history.csv");
    const double ke = t.column("kinetic_energy").front();
    EXPECT_EQ(t.column("particles").back(), 500) << strategy << ": 400 gauge particles back, 100 grip particles untouched";
    EXPECT_EQ(t.column("refinement/children_total").back(), 1600) << strategy;
    const double refine_ke = std::abs(t.column("refinement/kinetic_energy_change_total").back()) / ke;
    const double coarsen_ke = t.column("coarsening/kinetic_energy_change_total").back();
    const double spread = t.column("coarsening/velocity_spread_energy_total").back();
    std::printf("[measured] %s: relative drift of mass %.1e, momentum_x %.1e, kinetic energy %.1e; kinetic energy "
                "changed by refinement %.1e, by coarsening %.2e J (velocity spread of the merged particles %.2e J, total "
                "kinetic energy %.4g J)\n",
                strategy.c_str(), drift(t.column("mass")), drift(t.column("momentum_x")), drift(t.column("kinetic_energy")),
                refine_ke, coarsen_ke, spread, ke);
    EXPECT_LT(drift(t.column("mass")), 1e-14) << strategy;
    EXPECT_LT(drift(t.column("momentum_x")), 1e-13) << strategy;
    // Children copy their parent's velocity: a round-off change only (1600 children).
    EXPECT_LT(refine_ke, 1e-15 * 1600) << strategy;
    // A merge loses exactly the energy of its velocity spread (eq. 31), up to round-off.
    EXPECT_NEAR(coarsen_ke, -spread, 1e-15 * 1600 * ke) << strategy;
  }
}

void families_keep_their_kinetic_energy_as_in_fig5b() {
  const DeckRun& r = run("family");
  ASSERT_EQ(r.status, 0) << r.log;
  const std::string cmd = "/usr/bin/python3 " + kDir + "plot_families.py " + r.out.string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  ASSERT_TRUE(fs::exists(r.out / "families.png"));
  Table t = read_csv(r.out / "families.csv");
  ASSERT_EQ(t.names.size(), 7u);
  for (int k = 0; k < 3; ++k) {
    auto ke = t.column(t.names[1 + 2 * k]);
    auto carriers = t.column(t.names[2 + 2 * k]);
    bool split = false, merged_back = false;
    for (std::size_t row = 0; row < carriers.size(); ++row) {
      if (carriers[row] == 4) split = true;
      if (split && carriers[row] == 1) merged_back = true;
    }
    EXPECT_TRUE(split && merged_back) << t.names[1 + 2 * k] << " was split and merged back";
    std::printf("[measured] %s: relative change over the run %.1e\n", t.names[1 + 2 * k].c_str(), drift(ke));
    // The strip translates without strain: what changes the energy is round-off and the weak
    // stresses of the split's density disturbance.
    EXPECT_LT(drift(ke), 1e-12) << t.names[1 + 2 * k];
  }
}

void family_coarsening_gives_the_lattice_back_as_in_fig6() {
  ASSERT_EQ(run("family").status, 0);
  ASSERT_EQ(run("neighbour").status, 0);
  LatticeDeviation family = lattice_deviation(run("family").out), neighbour = lattice_deviation(run("neighbour").out);
  std::printf("[measured] final gauge particles from the translated lattice, in spacings: family-based max %.2e mean "
              "%.2e (%zu particles); neighbour-based max %.3f mean %.3f (%zu particles)\n",
              family.max, family.mean, family.gauge_particles, neighbour.max, neighbour.mean, neighbour.gauge_particles);
  EXPECT_EQ(family.gauge_particles, 400u);
  EXPECT_LT(family.max, 1e-6);
  EXPECT_LT(10 * family.max, neighbour.max);
  EXPECT_LT(10 * family.mean, neighbour.mean);
}

}  // namespace

// One test for the checks of the two runs: CTest runs each test in a process of its own, and
// separate tests would each run the decks again.
TEST(TensileConservation, ThroughRefinementAndCoarseningAsInFigs5bAnd6) {
  using adaptsph::testing::check_property;
  check_property("mass, momentum and kinetic energy", mass_momentum_and_kinetic_energy_through_refinement_and_coarsening);
  check_property("families keep their kinetic energy (Fig. 5b)", families_keep_their_kinetic_energy_as_in_fig5b);
  check_property("family coarsening gives the lattice back (Fig. 6)", family_coarsening_gives_the_lattice_back_as_in_fig6);
}
