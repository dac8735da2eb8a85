// contact/penalty_mesh: the penalty force between particles and triangle-mesh bodies (eq. 17),
//   F(d) = psi ((R - d)^4 - (R - s)^2 (R - d)^2) / (R^2 s (2R - s))   for d <= R, else 0,
// along the surface's outward direction at the closest point, with F(0) = psi, repulsive for d < s
// and attractive for s < d < R (attraction only when asked). Optional normal damping and regularised
// Coulomb friction act on the velocity relative to the body. Each particle meets each surface feature
// (face, edge, vertex) at which its distance is locally smallest once, so a flat mesh pushes the same
// wherever its triangles meet. The opposite forces are summed on the body (force and torque about its
// reference point, applied where the particle is, so momentum and angular momentum balance exactly).
// With reference_mass the spring follows each particle's size, a = (m / m_ref)^(1/dim): R and s
// scale with a, psi with a^(dim-1) (the same pressure per wetted area), so the children of a split
// meet the wall as their parent did at its own scale, and their step shrinks with a, as the CFL step.
// With reference_spacing as well, R and s stay fixed and a particle's distance is counted from its
// own surface, half its spacing out from its centre: d + (1 - a) s_ref / 2. The outer children of
// a split have their parent's surface, so a split (or merge) in contact with a flat wall keeps the
// contact force and energy; with R scaled instead, the outer children land deep inside their own
// smaller range and are thrown off.
#include "contact.hpp"
#include "mesh.hpp"

#include <adaptsph/groups.hpp>
#include <adaptsph/parallel.hpp>
#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace adaptsph::contact {
namespace {

class PenaltyMesh : public Module {
 public:
  explicit PenaltyMesh(const ModuleArgs& a)
      : block_(a.block_path),
        body_names_(a.params.names("bodies")),
        bodies_where_(a.params.where("bodies")),
        groups_(a.params.names("groups")),
        groups_where_(a.params.where("groups")),
        psi_(a.params.real("psi")),
        R_(a.params.real("range")),
        s_(a.params.has("switch_distance") ? a.params.real("switch_distance") : R_),
        attraction_(a.params.boolean("attraction")),
        damping_(a.params.real("damping")),
        friction_(a.params.real("friction")),
        friction_velocity_(a.params.real("friction_velocity")),
        stick_limit_(a.params.boolean("friction_stick_limit")),
        factor_(a.params.real("time_step_factor")),
        reference_mass_(a.params.has("reference_mass") ? a.params.real("reference_mass") : 0.0),
        reference_spacing_(a.params.has("reference_spacing") ? a.params.real("reference_spacing") : 0.0),
        dim_(a.dimension) {
    if (body_names_.empty())
      throw a.params.param_error("bodies", "names no body", {"name [Bodies] sub-blocks, e.g. bodies = floor"});
    if (!(s_ <= R_))
      throw a.params.param_error("switch_distance", "must not exceed 'range'", {"s = R (the default) gives a purely repulsive force"});
    if (reference_spacing_ > 0 && reference_mass_ <= 0)
      throw a.params.param_error("reference_spacing", "needs 'reference_mass'",
                                 {"a particle's size is (m / reference_mass)^(1/dim) times reference_spacing"});
    // A particle's surface is at most reference_spacing / 2 inside its centre's distance.
    if (reference_spacing_ > 0 && !(R_ >= reference_spacing_ / 2))
      throw a.params.param_error("reference_spacing", "is more than twice 'range': the smallest particles could never touch",
                                 {"with reference_spacing the range is counted from the particle's centre at the reference size; "
                                  "take range >= reference_spacing / 2 (range = reference_spacing / 2: contact begins at the surface)"});
    // |dF/dd| is largest at d = 0 (eq. 17 differentiated).
    stiffness_ = psi_ * (4 * R_ * R_ - 2 * (R_ - s_) * (R_ - s_)) / (R_ * s_ * (2 * R_ - s_));
  }

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::contact);
    position_ = d.reads<Vector>("position");
    velocity_ = d.reads<Vector>("velocity");
    mass_ = d.reads<Scalar>("mass");
    acceleration_ = d.writes<Vector>("acceleration");
  }

  void setup(Simulation& sim) override {
    groups_.resolve(sim.particles, groups_where_);
    publish(sim, 0, R_, 1.0, 0.0);
  }

  // The energy dissipated, and for each particle deep behind a body's surface the depth at which
  // it first got there (the "going through" stop judges how much deeper it has gone since).
  void save_state(StateWriter& w, const Simulation&) const override {
    w.write("dissipated_energy", dissipated_);
    std::vector<std::int64_t> particle, body;
    std::vector<double> depth;
    for (const auto& [key, entered] : deep_) {
      particle.push_back(key.first);
      body.push_back(static_cast<std::int64_t>(key.second));
      depth.push_back(entered);
    }
    w.write("deep_particle_ids", std::span<const std::int64_t>(particle));
    w.write("deep_bodies", std::span<const std::int64_t>(body));
    w.write("deep_entry_depths", std::span<const double>(depth));
  }
  void restore_state(const StateReader& r, Simulation&) override {
    dissipated_ = r.real("dissipated_energy");
    deep_.clear();
    if (!r.has("deep_particle_ids")) return;  // a checkpoint written before the depths were kept
    const std::vector<std::int64_t> particle = r.integers("deep_particle_ids"), body = r.integers("deep_bodies");
    const std::vector<double> depth = r.reals("deep_entry_depths");
    if (body.size() != particle.size() || depth.size() != particle.size())
      throw RunError("[" + block_ + "] the checkpoint's deep_particle_ids, deep_bodies and deep_entry_depths differ in length");
    for (std::size_t k = 0; k < particle.size(); ++k) {
      if (body[k] < 0 || static_cast<std::size_t>(body[k]) >= body_names_.size())
        throw RunError("[" + block_ + "] the checkpoint names body " + std::to_string(body[k]) + " of " +
                       std::to_string(body_names_.size()));
      deep_[{particle[k], static_cast<std::size_t>(body[k])}] = depth[k];
    }
  }

  void run(Stage, Simulation& sim) override {
    if (meshes_.empty()) resolve(sim);
    through_ = {};
    deep_now_.clear();
    Particles& p = sim.particles;
    const std::size_t n = p.size();
    const int D = dim_;
    const double* x = position_.in(p);
    const double* v = velocity_.in(p);
    const double* m = mass_.in(p);
    double* acc = acceleration_.in(p);
    force_.resize(n);
    potential_.resize(n);
    dissipation_.resize(n);
    count_.resize(n);
    nearest_.resize(n);
    nearest_fraction_.resize(n);
    long long contacts = 0;
    double min_distance = R_, min_fraction = 1.0, potential = 0.0, dissipation = 0.0;
    for (std::size_t b = 0; b < bodies_.size(); ++b) {
      Body& body = *bodies_[b];
      const ContactMesh& mesh = *meshes_[b];
#pragma omp parallel if (n >= 256)
      {
        std::vector<SurfaceContact> found;
#pragma omp for schedule(dynamic, 256)
        for (std::size_t i = 0; i < n; ++i) {
          force_[i] = {0.0, 0.0, 0.0};
          potential_[i] = dissipation_[i] = 0.0;
          count_[i] = 0;
          nearest_[i] = R_;
          nearest_fraction_[i] = 1.0;
          if (!groups_.contains(p.group[i])) continue;
          const Spring k = spring(m[i]);
          const Vec3 xi{x[i * D], x[i * D + 1], D == 3 ? x[i * D + 2] : 0.0};
          mesh.find(body.to_body(xi), k.R - k.offset, found);
          if (found.empty()) continue;
          // More than half the range behind the surface, and a tenth of the range deeper than when
          // it first got there: the contact's whole force has not stopped the particle, and soon
          // the contact will not see it. (A child a split put behind the surface is pushed out,
          // and one whose motion is prescribed along the surface stays where it is: neither counts.)
          for (const SurfaceContact& sc : found)
            if (sc.behind && sc.depth > 0.5 * k.R) {
#pragma omp critical(adaptsph_contact_through)
              {
                const auto key = std::make_pair(p.id[i], b);
                const auto before = deep_.find(key);
                const double entered = before != deep_.end() ? before->second : sc.depth;
                deep_now_[key] = entered;
                if (sc.depth > entered + 0.1 * k.R &&
                    (through_.particle < 0 || p.id[i] < p.id[static_cast<std::size_t>(through_.particle)]))
                  through_ = {static_cast<long long>(i), b, sc.depth, k.R};
              }
            }
          const Vec3 vi{v[i * D], v[i * D + 1], D == 3 ? v[i * D + 2] : 0.0};
          const Vec3 vrel = vi - body.velocity_at(xi);
          Vec3 f{0.0, 0.0, 0.0};
          for (const SurfaceContact& sc : found) {
            const Vec3 nrm = body.rotate(sc.normal);
            const double d = sc.distance + k.offset;  // from the particle's surface, with reference_spacing
            const double elastic = penalty(k, d);
            const double vn = dot(vrel, nrm);
            // Critical damping of the local spring, so a damping ratio means the same at any depth.
            const double c = damping_ > 0 ? 2 * damping_ * std::sqrt(local_stiffness(k, d) * m[i]) : 0.0;
            double fn = elastic - c * vn;
            // Damping may slow a particle leaving the surface, but not hold it there.
            if (!attraction_) fn = std::max(fn, 0.0);
            Vec3 fc = fn * nrm;
            if (friction_ > 0) {
              const Vec3 vt = vrel - vn * nrm;
              const double speed = norm(vt);
              double ft = friction_ * std::abs(fn) * std::min(1.0, speed / friction_velocity_);
              // The force that stops the sliding within the step (it acts for dt over the two half
              // kicks), shared among the particle's contacts: friction then cannot reverse the
              // sliding, so it is stable at any step and needs no limit of its own.
              if (stick_limit_ && sim.dt > 0) ft = std::min(ft, m[i] * speed / (sim.dt * static_cast<double>(found.size())));
              if (speed > 0) fc = fc + (-ft / speed) * vt;
            }
            f = f + fc;
            potential_[i] += energy(k, d);
            // Power of the non-conservative part against the relative motion.
            dissipation_[i] -= dot(fc - elastic * nrm, vrel);
            nearest_[i] = std::min(nearest_[i], sc.behind ? 0.0 : sc.distance);
            nearest_fraction_[i] = std::min(nearest_fraction_[i], sc.behind ? 0.0 : d / k.R);
          }
          count_[i] = static_cast<int>(found.size());
          force_[i] = f;
          for (int d = 0; d < D; ++d) acc[i * D + d] += f[d] / m[i];
        }
      }
      // Reaction on the body, summed in particle order so runs are reproducible.
      Vec3 F{0.0, 0.0, 0.0}, T{0.0, 0.0, 0.0};
      for (std::size_t i = 0; i < n; ++i) {
        if (count_[i] == 0) continue;
        const Vec3 xi{x[i * D], x[i * D + 1], D == 3 ? x[i * D + 2] : 0.0};
        F = F - force_[i];
        T = T - cross(xi - body.position, force_[i]);
        contacts += count_[i];
        potential += potential_[i];
        dissipation += dissipation_[i];
        min_distance = std::min(min_distance, nearest_[i]);
        min_fraction = std::min(min_fraction, nearest_fraction_[i]);
      }
      body.contact_force = body.contact_force + F;
      body.contact_torque = body.contact_torque + T;
    }
    deep_.swap(deep_now_);
    if (through_.particle >= 0) {
      const std::size_t i = static_cast<std::size_t>(through_.particle);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%.3g m behind the surface and going deeper, more than half the range R = %.3g m",
                    through_.depth, through_.R);
      throw RunError("[" + block_ + "] step " + std::to_string(sim.step) + ": particle id " + std::to_string(p.id[i]) +
                     " is going through body '" + body_names_[through_.body] + "' (" + buf +
                     "): the contact is too soft for this impact; raise psi (the force at the surface), or the range");
    }
    dissipated_ += dissipation * sim.dt;
    publish(sim, contacts, min_distance, min_fraction, potential);
  }

  double stable_time_step(const Simulation& sim) const override {
    const Particles& p = sim.particles;
    double m_min = std::numeric_limits<double>::infinity();
    const double* m = mass_.in(p);
    for (std::size_t i = 0; i < p.size(); ++i)
      if (groups_.contains(p.group[i])) m_min = std::min(m_min, m[i]);
    if (!std::isfinite(m_min)) return m_min;
    // A particle on the penalty spring oscillates at omega = sqrt(k / m); damping and regularised
    // friction add rates 2 zeta omega and mu psi / (m v_reg), which an explicit step must resolve.
    // Scaled springs: k / m goes as a^-2 and psi / m as a^-1, so the lightest particle is the fastest.
    const Spring k = spring(m_min);
    const double omega = std::sqrt(stiffness_ * k.stiffness / m_min);
    double rate = omega * std::max(1.0, damping_);
    if (friction_ > 0 && !stick_limit_) rate = std::max(rate, friction_ * k.psi / (m_min * friction_velocity_));
    return factor_ / rate;
  }

 private:
  // The spring of a particle of mass m: psi, R, s, its stiffness |F'(0)| relative to the deck's,
  // and what is added to its centre's distance from the wall.
  struct Spring {
    double psi, R, s, stiffness, offset;
  };
  Spring spring(double m) const {
    if (reference_mass_ <= 0) return {psi_, R_, s_, 1.0, 0.0};
    const double a = std::pow(m / reference_mass_, 1.0 / dim_);
    const double area = dim_ == 3 ? a * a : a;
    if (reference_spacing_ > 0) return {psi_ * area, R_, s_, area, (1 - a) * reference_spacing_ / 2};
    return {psi_ * area, R_ * a, s_ * a, area / a, 0.0};
  }
  // Eq. 17, without its attractive part unless asked.
  double penalty(const Spring& k, double d) const {
    const double R = k.R, s = k.s;
    if (d >= R) return 0.0;
    const double u = R - d, w = R - s;
    const double f = k.psi * (u * u * u * u - w * w * u * u) / (R * R * s * (2 * R - s));
    return attraction_ ? f : std::max(f, 0.0);
  }
  // |dF/dd| at distance d, the stiffness of the penalty spring there.
  double local_stiffness(const Spring& k, double d) const {
    const double R = k.R, s = k.s;
    if (d >= R) return 0.0;
    const double u = R - d, w = R - s;
    return std::max(k.psi * (4 * u * u * u - 2 * w * w * u) / (R * R * s * (2 * R - s)), 0.0);
  }
  // The work the force does from d out to R (the potential energy of the contact).
  double energy(const Spring& k, double d) const {
    const double R = k.R, s = k.s, w = R - s;
    auto G = [&](double u) {  // antiderivative of F in u = R - d
      return k.psi * (u * u * u * u * u / 5 - w * w * u * u * u / 3) / (R * R * s * (2 * R - s));
    };
    if (d >= R) return 0.0;
    const double u = R - d;
    if (attraction_) return G(u);
    return u > w ? G(u) - G(w) : 0.0;
  }

  void resolve(Simulation& sim) {
    for (const auto& name : body_names_) {
      Body* b = sim.bodies.find(name);
      if (!b) {
        auto known = sim.bodies.names();
        throw InputError(bodies_where_, "[" + block_ + "] 'bodies': there is no body '" + name + "'",
                         {known.empty() ? "the deck has no [Bodies] block" : suggestion_note(name, known, "bodies")});
      }
      bodies_.push_back(b);
      meshes_.push_back(std::make_unique<ContactMesh>(b->mesh));
    }
  }

  void publish(Simulation& sim, long long contacts, double min_distance, double min_fraction, double potential) const {
    sim.monitors[block_ + "/contacts"] = static_cast<double>(contacts);
    sim.monitors[block_ + "/min_distance"] = min_distance;
    sim.monitors[block_ + "/min_distance_fraction"] = min_fraction;
    sim.monitors[block_ + "/potential_energy"] = potential;
    sim.monitors[block_ + "/dissipated_energy"] = dissipated_;
  }

  std::string block_;
  std::vector<std::string> body_names_;
  SourceLocation bodies_where_;
  GroupSelection groups_;
  SourceLocation groups_where_;
  double psi_, R_, s_;
  bool attraction_;
  double damping_, friction_, friction_velocity_;
  bool stick_limit_;
  double factor_;
  double reference_mass_;     // 0: one spring for every particle
  double reference_spacing_;  // 0: R and s scale with the particle's size
  int dim_;
  double stiffness_ = 0.0;
  double dissipated_ = 0.0;
  std::vector<Body*> bodies_;
  std::vector<std::unique_ptr<ContactMesh>> meshes_;
  std::vector<Vec3> force_;
  std::vector<double> potential_, dissipation_, nearest_, nearest_fraction_;
  std::vector<int> count_;
  // A particle going through a body, when one is (particle < 0: none).
  struct Through {
    long long particle = -1;
    std::size_t body = 0;
    double depth = 0.0, R = 0.0;
  } through_;
  // (particle id, body) -> the depth at which a particle first got more than R / 2 behind a
  // surface, for the particles there at the last evaluation, and at this one.
  std::map<std::pair<std::int64_t, std::size_t>, double> deep_, deep_now_;
  FieldReader<Vector> position_, velocity_;
  FieldReader<Scalar> mass_;
  FieldWriter<Vector> acceleration_;
};

}  // namespace

void register_penalty_mesh(Registrar& r) {
  Schema s("contact", "penalty_mesh",
           "Penalty contact between particles and triangle-mesh bodies (eq. 17): F(d) = psi ((R-d)^4 - (R-s)^2 (R-d)^2) "
           "/ (R^2 s (2R-s)) along the surface normal, F(0) = psi, zero beyond R; optional damping and Coulomb "
           "friction. Publishes <block>/contacts, min_distance, min_distance_fraction (of the particle's R), potential_energy and dissipated_energy; the reaction "
           "goes to the body (<body block>/force_x, ...). Limits the step to time_step_factor / sqrt(k / m), "
           "k = |F'(0)|.");
  s.names("bodies", "the [Bodies] blocks the particles meet");
  add_groups_param(s, "that meet the bodies");
  s.real("psi", dim::force, "psi: the force at zero distance, F(0) (2D: per unit thickness)").above(0);
  s.real("range", dim::length, "R: the distance up to which a contact acts").above(0);
  s.real("switch_distance", dim::length, "s: where the force turns from repulsion to attraction (default R: repulsive only)")
      .optional()
      .above(0);
  s.boolean("attraction", "keep the attractive part of eq. 17 between s and R").optional("false");
  s.real("damping", dim::none,
         "normal damping as a fraction of critical, zeta: force -2 zeta sqrt(k(d) m) v_n with k(d) = |F'(d)|, the local stiffness")
      .optional("0")
      .at_least(0);
  s.real("friction", dim::none, "Coulomb friction coefficient mu").optional("0").at_least(0);
  s.real("friction_velocity", dim::velocity, "sliding speed below which friction is proportional to it (regularisation)")
      .optional("1 mm/s")
      .above(0);
  s.boolean("friction_stick_limit",
            "friction never exceeds the force that stops the sliding within one step, m |v_t| / dt, so a particle can "
            "stick, and friction no longer limits the step: friction_velocity may then be far below the sliding speeds "
            "(default: the step is limited to 0.3 m v_reg / (mu psi))")
      .optional("false");
  s.real("reference_mass", dim::mass,
         "the particle mass psi, range and switch_distance are meant for; a particle of mass m then gets R and s "
         "times a = (m / reference_mass)^(1/dim) and psi times a^(dim-1), so split and merged particles keep the "
         "wall pressure and a step that scales with their size (default: one spring for every particle)")
      .optional()
      .above(0);
  s.real("reference_spacing", dim::length,
         "the particle spacing of reference_mass; with it R and s stay fixed and each particle's distance is counted "
         "from its own surface, d + (1 - a) reference_spacing / 2, so a split or merge in contact keeps the contact "
         "force and energy (needs reference_mass; at most 2 range)")
      .optional()
      .above(0);
  s.real("time_step_factor", dim::none, "the step is at most this times 1 / sqrt(k / m_min)").optional("0.3").above(0).at_most(2);
  r.add<PenaltyMesh>(std::move(s));
}

}  // namespace adaptsph::contact
