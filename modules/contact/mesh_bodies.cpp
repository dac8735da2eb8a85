// body/*: triangle-mesh bodies, read from STL/OBJ files or generated (plane, box, cylinder, torus,
// cutting tool), that are fixed, move with a prescribed velocity, or are free rigid bodies driven
// by gravity and the contact forces.
//
// A free rigid body is integrated with the same kick-drift-kick split as the particles' leapfrog,
// so particles and body exchange momentum at the same instants:
//   predict:     P += F dt/2, L += tau dt/2; x_c += dt P / M; rotation drift over dt
//   (contact forces at the new positions)
//   integration: P += F dt/2, L += tau dt/2
// The rotation drift is the free rigid rotor split into rotations about the principal axes,
// R1(dt/2) R2(dt/2) R3(dt) R2(dt/2) R1(dt/2) (Dullweber, Leimkuhler and McLachlan 1997): each factor
// is an exact rotation, so the scheme is symplectic, time-reversible, and keeps |L| and the world
// angular momentum exactly; the orientation is a unit quaternion.
#include "contact.hpp"
#include "mesh.hpp"

#include <adaptsph/simulation.hpp>
#include <adaptsph/state.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace adaptsph::contact {
namespace {

namespace fs = std::filesystem;

Vec3 to3(const std::vector<double>& v) { return {v.size() > 0 ? v[0] : 0.0, v.size() > 1 ? v[1] : 0.0, v.size() > 2 ? v[2] : 0.0}; }

// Builds the body-frame-free world mesh of each shape from its parameters.
TriangleMesh build_shape(const std::string& type, const Params& p, int dim) {
  auto length = [&](const char* n) { return p.real(n); };
  if (type == "mesh_file") {
    fs::path file = p.string("file");
    if (file.is_relative() && p.where("file").file) file = fs::path(p.where("file").file->name).parent_path() / file;
    TriangleMesh m;
    try {
      m = read_mesh_file(file);
    } catch (const std::exception& e) {
      throw p.param_error("file", e.what());
    }
    const double scale = p.real("scale");
    const Vec3 shift = p.has("translation") ? to3(p.vector("translation")) : Vec3{0.0, 0.0, 0.0};
    for (auto& v : m.vertices) v = scale * v + shift;
    if (p.boolean("flip_normals")) flip_orientation(m);
    return m;
  }
  if (type == "plane") {
    Vec3 n = normalized(to3(p.vector("normal")));
    if (norm(n) == 0) throw p.param_error("normal", "the normal must not be zero");
    const int div = static_cast<int>(p.integer("divisions"));
    if (dim == 2) return make_segment(to3(p.vector("point")), n, length("length"), div);
    return make_plane(to3(p.vector("point")), n, length("length"), p.has("width") ? length("width") : length("length"), div);
  }
  if (type == "cuboid") {
    Vec3 lo = to3(p.vector("origin")), size = to3(p.vector("size"));
    for (int d = 0; d < dim; ++d)
      if (!(size[d] > 0)) throw p.param_error("size", "every edge length must be positive");
    if (dim == 2) {
      lo[2] = -0.5 * kPrismDepth;
      size[2] = kPrismDepth;
    }
    return make_box(lo, size);
  }
  if (type == "cylinder") {
    const Vec3 c = to3(p.vector("centre"));
    const int seg = static_cast<int>(p.integer("segments"));
    if (dim == 2) return extrude(circle_outline(c[0], c[1], length("radius"), seg), -0.5 * kPrismDepth, 0.5 * kPrismDepth);
    if (!p.has("length")) throw p.param_error("radius", "a cylinder in 3D needs 'length'");
    return make_cylinder(c, to3(p.vector("axis")), length("radius"), length("length"), seg);
  }
  if (type == "torus") {
    if (dim == 2)
      throw p.param_error("major_radius", "a torus exists in 3D only", {"in 2D, use two cylinders (discs) for its cross-section"});
    if (!(p.real("minor_radius") < p.real("major_radius")))
      throw p.param_error("minor_radius", "must be smaller than major_radius (a ring torus)");
    return make_torus(to3(p.vector("centre")), to3(p.vector("axis")), length("major_radius"), length("minor_radius"),
                      static_cast<int>(p.integer("segments")), static_cast<int>(p.integer("tube_segments")));
  }
  // cutting_tool
  Polygon outline;
  try {
    outline = cutting_tool_outline(p.real("rake_angle"), p.real("clearance_angle"), p.real("edge_radius"),
                                   p.real("face_length"), static_cast<int>(p.integer("arc_segments")));
  } catch (const std::invalid_argument& e) {
    throw p.param_error(std::string(e.what()).rfind("edge", 0) == 0 ? "edge_radius" : "rake_angle", e.what());
  }
  const bool towards_plus_x = p.string("direction") == "+x";
  const Vec3 tip = to3(p.vector("tip"));
  for (auto& q : outline) {
    if (towards_plus_x) q[0] = -q[0];
    q[0] += tip[0];
    q[1] += tip[1];
  }
  if (towards_plus_x) std::reverse(outline.begin(), outline.end());
  const double half = dim == 2 ? 0.5 * kPrismDepth : 0.5 * (p.has("width") ? p.real("width") : p.real("face_length"));
  return extrude(outline, tip[2] - half, tip[2] + half);
}

std::array<double, 4> quaternion_multiply(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return {a[0] * b[0] - a[1] * b[1] - a[2] * b[2] - a[3] * b[3], a[0] * b[1] + a[1] * b[0] + a[2] * b[3] - a[3] * b[2],
          a[0] * b[2] - a[1] * b[3] + a[2] * b[0] + a[3] * b[1], a[0] * b[3] + a[1] * b[2] - a[2] * b[1] + a[3] * b[0]};
}

std::array<double, 9> rotation_matrix(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

std::array<double, 4> quaternion_from_matrix(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  q.normalize();
  return {q.w(), q.x(), q.y(), q.z()};
}

class MeshBody : public Module {
 public:
  MeshBody(const ModuleArgs& a, const std::string& type) : block_(a.block_path), name_(a.block_name), dim_(a.dimension) {
    const Params& p = a.params;
    mesh_ = build_shape(type, p, dim_);
    if (mesh_.triangles.empty()) throw p.block_error("the mesh has no triangles");
    closed_problem_ = closedness_problem(mesh_);
    // Closed meshes are oriented outwards, whatever the file said.
    if (closed_problem_.empty() && mass_properties(mesh_).volume < 0) flip_orientation(mesh_);
    const std::string motion = p.string("motion");
    motion_ = motion == "fixed" ? Motion::fixed : motion == "prescribed" ? Motion::prescribed : Motion::rigid;
    if (motion_ == Motion::prescribed) {
      if (!p.has("velocity"))
        throw p.param_error("motion", "prescribed needs 'velocity'", {"e.g. velocity = '-2 m/s, 0' or '0, -v0 * min(t / t_ramp, 1)'"});
      velocity_ = p.vector_function("velocity");
      for (const auto& c : velocity_.components)
        if (c.uses_space())
          throw p.param_error("velocity", "a body's velocity may depend on t only, not on x, y, z", {"the whole mesh moves as one; rotation is not prescribed"});
    } else if (p.has("velocity")) {
      throw p.param_error("velocity", "needs motion = prescribed", {"a rigid body starts with 'initial_velocity'"});
    }
    if (motion_ == Motion::rigid) setup_rigid(p);
  }

  void declare(ModuleDeclaration& d) override {
    d.runs_at(Stage::acceleration);
    if (motion_ != Motion::fixed) d.runs_at(Stage::predict);
    d.runs_at(Stage::integration);
  }

  void setup(Simulation& sim) override {
    body_ = &sim.bodies.add(name_);
    body_->free = motion_ == Motion::rigid;
    body_->mesh = mesh_;
    body_->position = centre_;
    body_->rotation = rotation_matrix(q_);
    if (motion_ == Motion::prescribed) body_->velocity = velocity_({0.0, 0.0, 0.0}, sim.time);
    if (motion_ == Motion::rigid) update_rates();
    start_ = centre_;
    publish(sim);
  }

  // The body's own motion state is the framework's (Body, saved with the bodies); these are the
  // rigid body's integrals beside it.
  void save_state(StateWriter& w, const Simulation&) const override {
    w.write("orientation", std::span<const double>(q_));
    w.write("momentum", std::span<const double>(momentum_));
    w.write("angular_momentum", std::span<const double>(angular_momentum_));
    w.write("impulse", std::span<const double>(impulse_));
    w.write("previous_force", std::span<const double>(previous_force_));
  }
  void restore_state(const StateReader& r, Simulation&) override {
    auto copy = [&](const char* name, auto& into) {
      const auto v = r.reals(name);
      if (v.size() != into.size()) throw RunError(block_ + ": checkpoint's '" + name + "' has the wrong size");
      std::copy(v.begin(), v.end(), into.begin());
    };
    copy("orientation", q_);
    copy("momentum", momentum_);
    copy("angular_momentum", angular_momentum_);
    copy("impulse", impulse_);
    copy("previous_force", previous_force_);
  }

  void run(Stage stage, Simulation& sim) override {
    Body& b = *body_;
    if (stage == Stage::acceleration) {
      // The force of the last evaluation, which the particles' first half kick of this step used.
      previous_force_ = b.contact_force;
      b.contact_force = b.contact_torque = Vec3{0.0, 0.0, 0.0};
      return;
    }
    const double dt = sim.dt;
    // The leapfrog gives the particles dt/2 of the contact force before and after each step: the
    // impulse with the same weights is what they lost, to round-off.
    if (stage == Stage::integration) impulse_ = impulse_ + (0.5 * dt) * (previous_force_ + b.contact_force);
    if (motion_ == Motion::prescribed) {
      if (stage == Stage::predict) {
        // The midpoint velocity drifts the body and is its velocity while the contact forces are
        // evaluated, as the particles' half-step velocity is theirs.
        b.velocity = velocity_({0.0, 0.0, 0.0}, sim.time + 0.5 * dt);
        for (int d = 0; d < dim_; ++d) b.position[d] += dt * b.velocity[d];
      } else {
        publish(sim);
      }
      return;
    }
    if (motion_ == Motion::fixed) {
      publish(sim);
      return;
    }
    kick(b, 0.5 * dt);
    if (stage == Stage::predict) {
      for (int d = 0; d < dim_; ++d) b.position[d] += dt * momentum_[d] / mass_;
      drift_rotation(dt);
      b.rotation = rotation_matrix(q_);
    }
    update_rates();
    if (stage == Stage::integration) publish(sim);  // the end-of-step velocity, after the second half kick
  }

 private:
  enum class Motion { fixed, prescribed, rigid };

  void setup_rigid(const Params& p) {
    const bool closed = closed_problem_.empty();
    MassProperties mp;
    if (closed) mp = mass_properties(mesh_);
    // 2D meshes are prisms of depth kPrismDepth: per unit thickness, divide by it.
    const double per_thickness = dim_ == 2 ? 1.0 / kPrismDepth : 1.0;
    Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
    Vec3 centre{0.0, 0.0, 0.0};
    if (p.has("density")) {
      if (!closed)
        throw p.param_error("density", "the mass cannot follow from 'density': the mesh is not closed", {closed_problem_, "give 'mass', 'inertia' and 'centre_of_mass' instead"});
      if (p.has("mass")) throw p.param_error("mass", "give 'mass' or 'density', not both");
      const double rho = p.real("density");
      mass_ = rho * mp.volume * per_thickness;
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) inertia(i, j) = rho * mp.inertia[3 * i + j] * per_thickness;
      centre = mp.centroid;
    } else if (p.has("mass")) {
      mass_ = p.real("mass");
      if (p.has("inertia")) {
        auto I = p.vector("inertia");
        for (int d = 0; d < 3; ++d) inertia(d, d) = I[d];
      } else if (closed) {
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) inertia(i, j) = mass_ / mp.volume * mp.inertia[3 * i + j];
      } else {
        throw p.param_error("mass", "a rigid body with an open mesh needs 'inertia'", {closed_problem_});
      }
      if (p.has("centre_of_mass")) centre = to3(p.vector("centre_of_mass"));
      else if (closed) centre = mp.centroid;
      else throw p.param_error("mass", "a rigid body with an open mesh needs 'centre_of_mass'");
    } else {
      throw p.param_error("motion", "rigid needs 'density' (closed meshes) or 'mass'");
    }
    if (dim_ == 2) centre[2] = 0.0;
    if (p.has("centre_of_mass") && p.has("density")) centre = to3(p.vector("centre_of_mass"));
    // Body frame: origin at the centre of mass, axes along the principal axes (3D).
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
    if (dim_ == 3) {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(inertia);
      axes = eig.eigenvectors();
      if (axes.determinant() < 0) axes.col(2) *= -1;
      for (int k = 0; k < 3; ++k) principal_[k] = eig.eigenvalues()[k];
    } else {
      principal_ = {0.0, 0.0, inertia(2, 2)};
    }
    if (!(principal_[2] > 0) || (dim_ == 3 && !(principal_[0] > 0)))
      throw p.param_error(p.has("inertia") ? "inertia" : "motion", "the moments of inertia must be positive");
    for (auto& v : mesh_.vertices) {
      Eigen::Vector3d X = axes.transpose() * Eigen::Vector3d(v[0] - centre[0], v[1] - centre[1], v[2] - centre[2]);
      v = {X[0], X[1], X[2]};
    }
    centre_ = centre;
    q_ = quaternion_from_matrix(axes);
    gravity_ = p.has("gravity") ? to3(p.vector("gravity")) : Vec3{0.0, 0.0, 0.0};
    Vec3 v0 = p.has("initial_velocity") ? to3(p.vector("initial_velocity")) : Vec3{0.0, 0.0, 0.0};
    momentum_ = mass_ * v0;
    Vec3 w0 = p.has("initial_angular_velocity") ? to3(p.vector("initial_angular_velocity")) : Vec3{0.0, 0.0, 0.0};
    if (dim_ == 2) w0 = {0.0, 0.0, w0[2]};
    Eigen::Vector3d L = inertia * Eigen::Vector3d(w0[0], w0[1], w0[2]);
    angular_momentum_ = {L[0], L[1], L[2]};
  }

  // Half a kick with the current contact force and torque plus gravity.
  void kick(const Body& b, double h) {
    for (int d = 0; d < dim_; ++d) momentum_[d] += h * (b.contact_force[d] + mass_ * gravity_[d]);
    if (dim_ == 2) angular_momentum_[2] += h * b.contact_torque[2];
    else for (int d = 0; d < 3; ++d) angular_momentum_[d] += h * b.contact_torque[d];
  }

  void drift_rotation(double dt) {
    auto rotate_about = [&](int k, double angle) {
      std::array<double, 4> dq{std::cos(0.5 * angle), 0.0, 0.0, 0.0};
      dq[1 + k] = std::sin(0.5 * angle);
      q_ = quaternion_multiply(q_, dq);
    };
    if (dim_ == 2) {
      rotate_about(2, dt * angular_momentum_[2] / principal_[2]);
    } else {
      // Body-frame angular momentum; each factor turns it about one principal axis.
      const Body probe = [&] { Body t; t.rotation = rotation_matrix(q_); return t; }();
      Vec3 Pi = probe.rotate_back(angular_momentum_);
      const std::pair<int, double> split[] = {{0, 0.5}, {1, 0.5}, {2, 1.0}, {1, 0.5}, {0, 0.5}};
      for (auto [k, f] : split) {
        const double angle = f * dt * Pi[k] / principal_[k];
        rotate_about(k, angle);
        // Pi <- Q_k(angle)^T Pi: its component along axis k is unchanged.
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const double c = std::cos(angle), s = std::sin(angle);
        const double pi = c * Pi[i] + s * Pi[j], pj = -s * Pi[i] + c * Pi[j];
        Pi[i] = pi;
        Pi[j] = pj;
      }
    }
    const double n = std::sqrt(q_[0] * q_[0] + q_[1] * q_[1] + q_[2] * q_[2] + q_[3] * q_[3]);
    for (auto& c : q_) c /= n;
  }

  // Velocity and angular velocity of the body from its momenta.
  void update_rates() {
    Body& b = *body_;
    for (int d = 0; d < 3; ++d) b.velocity[d] = momentum_[d] / mass_;
    if (dim_ == 2) {
      b.angular_velocity = {0.0, 0.0, angular_momentum_[2] / principal_[2]};
      return;
    }
    Vec3 Pi = b.rotate_back(angular_momentum_);
    for (int k = 0; k < 3; ++k) Pi[k] /= principal_[k];
    b.angular_velocity = b.rotate(Pi);
  }

  void publish(Simulation& sim) const {
    const Body& b = *body_;
    const char* axis[] = {"x", "y", "z"};
    for (int d = 0; d < dim_; ++d) {
      sim.monitors[block_ + "/force_" + axis[d]] = b.contact_force[d];
      sim.monitors[block_ + "/impulse_" + axis[d]] = impulse_[d];
      sim.monitors[block_ + "/displacement_" + axis[d]] = b.position[d] - start_[d];
      sim.monitors[block_ + "/velocity_" + axis[d]] = b.velocity[d];
    }
    if (motion_ != Motion::rigid) return;
    double ke = 0.0;
    for (int d = 0; d < dim_; ++d) {
      sim.monitors[block_ + "/momentum_" + axis[d]] = momentum_[d];
      ke += 0.5 * momentum_[d] * momentum_[d] / mass_;
    }
    if (dim_ == 2) {
      ke += 0.5 * angular_momentum_[2] * angular_momentum_[2] / principal_[2];
      sim.monitors[block_ + "/angular_momentum_z"] = angular_momentum_[2];
    } else {
      Vec3 Pi = b.rotate_back(angular_momentum_);
      for (int k = 0; k < 3; ++k) ke += 0.5 * Pi[k] * Pi[k] / principal_[k];
      for (int d = 0; d < 3; ++d) sim.monitors[block_ + "/angular_momentum_" + axis[d]] = angular_momentum_[d];
    }
    sim.monitors[block_ + "/kinetic_energy"] = ke;
    // Potential energy in the body's gravity, zero at the start.
    double pe = 0.0;
    for (int d = 0; d < dim_; ++d) pe -= mass_ * gravity_[d] * (b.position[d] - start_[d]);
    sim.monitors[block_ + "/potential_energy"] = pe;
  }

  std::string block_, name_;
  int dim_;
  TriangleMesh mesh_;
  std::string closed_problem_;
  Motion motion_ = Motion::fixed;
  VectorExpression velocity_;
  Body* body_ = nullptr;
  Vec3 centre_{0.0, 0.0, 0.0}, start_{0.0, 0.0, 0.0};
  std::array<double, 4> q_{1.0, 0.0, 0.0, 0.0};
  double mass_ = 0.0;
  Vec3 principal_{0.0, 0.0, 0.0};
  Vec3 gravity_{0.0, 0.0, 0.0}, momentum_{0.0, 0.0, 0.0}, angular_momentum_{0.0, 0.0, 0.0};
  Vec3 impulse_{0.0, 0.0, 0.0}, previous_force_{0.0, 0.0, 0.0};
};

void add_motion_params(Schema& s) {
  s.choice("motion", {"fixed", "prescribed", "rigid"}, "how the body moves: held, with 'velocity', or driven by forces")
      .optional("fixed");
  s.vector_function("velocity", dim::velocity, "motion = prescribed: the body's velocity v(t), e.g. '0, -0.1 m/s'")
      .optional();
  s.real("density", dim::density, "rigid, closed mesh: mass and inertia from this uniform density").optional().above(0);
  s.real("mass", dim::mass, "rigid: the body's mass (2D: per unit thickness)").optional().above(0);
  s.vector("inertia", dim::mass * dim::area,
           "rigid: principal moments Ixx Iyy Izz about the centre of mass, along x, y, z at t = 0 "
           "(default: from the mass and the closed mesh; 2D uses Izz)")
      .optional()
      .components(3);
  s.vector("centre_of_mass", dim::length, "rigid: centre of mass (default: the closed mesh's centroid)").optional();
  s.vector("gravity", dim::acceleration, "rigid: gravitational acceleration acting on the body").optional();
  s.vector("initial_velocity", dim::velocity, "rigid: velocity of the centre of mass at t = 0").optional();
  s.vector("initial_angular_velocity", dim::frequency, "rigid: angular velocity at t = 0 (x y z; 2D uses z)")
      .optional()
      .components(3);
}

template <const char* Type>
class Typed : public MeshBody {
 public:
  explicit Typed(const ModuleArgs& a) : MeshBody(a, Type) {}
};

constexpr char kMeshFile[] = "mesh_file", kPlane[] = "plane", kBox[] = "cuboid", kCylinder[] = "cylinder",
               kTorus[] = "torus", kCuttingTool[] = "cutting_tool";

const char* kPrismNote = " In 2D the outline is extruded into a prism across z = 0 and the particles meet its side faces.";

}  // namespace

void register_bodies(Registrar& r) {
  {
    Schema s("body", kMeshFile,
             "A triangle surface mesh read from an STL (ASCII or binary) or OBJ file. In 2D the particles (z = 0) "
             "meet the mesh where it crosses the plane z = 0.");
    s.string("file", "mesh file, relative to the deck file; .stl or .obj, triangles only");
    s.real("scale", dim::none, "factor on the file's coordinates (e.g. 1e-3 for a file in mm)").optional("1").above(0);
    s.vector("translation", dim::length, "shift applied after scaling").optional();
    s.boolean("flip_normals", "reverse the triangles' orientation (open meshes: normals must face the particles)")
        .optional("false");
    add_motion_params(s);
    r.add<Typed<kMeshFile>>(std::move(s));
  }
  {
    Schema s("body", kPlane,
             std::string("A finite rectangular plane wall, one-sided: particles are kept on the side its normal points "
                         "to. In 2D a line segment (extruded).") + "");
    s.vector("point", dim::length, "centre of the rectangle (segment)");
    s.vector("normal", dim::none, "normal, towards the particles");
    s.real("length", dim::length, "edge length along the first in-plane axis (2D: the segment's length)").above(0);
    s.real("width", dim::length, "3D: edge length along the second in-plane axis (default: length)").optional().above(0);
    s.integer("divisions", "squares per edge, two triangles each").optional("1").at_least(1).at_most(10000);
    add_motion_params(s);
    r.add<Typed<kPlane>>(std::move(s));
  }
  {
    Schema s("body", kBox, std::string("An axis-aligned closed box (cuboid).") + kPrismNote);
    s.vector("origin", dim::length, "lower corner");
    s.vector("size", dim::length, "edge lengths");
    add_motion_params(s);
    r.add<Typed<kBox>>(std::move(s));
  }
  {
    Schema s("body", kCylinder,
             std::string("A closed cylinder with flat caps, its curved face a polygon of 'segments' sides. In 2D a disc.") +
                 kPrismNote);
    s.vector("centre", dim::length, "centre (3D: midway between the caps)");
    s.vector("axis", dim::none, "3D: direction of the axis").optional("0 0 1").components(3);
    s.real("radius", dim::length, "radius of the circle the polygon is inscribed in").above(0);
    s.real("length", dim::length, "3D: distance between the caps").optional().above(0);
    s.integer("segments", "sides of the polygon around the axis").optional("64").at_least(3).at_most(100000);
    add_motion_params(s);
    r.add<Typed<kCylinder>>(std::move(s));
  }
  {
    Schema s("body", kTorus, "A ring torus (3D only), the rigid body of the paper's Sect. 4.3.");
    s.vector("centre", dim::length, "centre");
    s.vector("axis", dim::none, "direction of the symmetry axis").optional("0 0 1").components(3);
    s.real("major_radius", dim::length, "distance from the centre to the tube's centre line").above(0);
    s.real("minor_radius", dim::length, "radius of the tube").above(0);
    s.integer("segments", "divisions around the axis").optional("64").at_least(3).at_most(100000);
    s.integer("tube_segments", "divisions around the tube").optional("32").at_least(3).at_most(100000);
    add_motion_params(s);
    r.add<Typed<kTorus>>(std::move(s));
  }
  {
    Schema s("body", kCuttingTool,
             std::string("An orthogonal-cutting tool (paper Sect. 4.4): rake face, clearance face and a rounded cutting "
                         "edge. 'tip' is the theoretical sharp tip where the two faces meet; the tool cuts towards "
                         "'direction', its rake face facing it (docs/contact.md gives the rounded edge's lowest point).") +
                 kPrismNote + " In 3D the prism spans 'width' along z.");
    s.vector("tip", dim::length, "the theoretical sharp tip");
    s.real("rake_angle", dim::none, "rake angle gamma, from the normal of the cutting direction (e.g. 6 deg)")
        .at_least(-1.5)
        .below(1.5707963);
    s.real("clearance_angle", dim::none, "clearance angle alpha, from the cutting direction (e.g. 7 deg)")
        .above(0)
        .below(1.5707963);
    s.real("edge_radius", dim::length, "radius of the cutting edge; 0 = sharp").optional("0").at_least(0);
    s.real("face_length", dim::length, "length of the rake and clearance faces").above(0);
    s.real("width", dim::length, "3D: extent along z (default: face_length)").optional().above(0);
    s.choice("direction", {"-x", "+x"}, "the direction the tool cuts in").optional("-x");
    s.integer("arc_segments", "segments of the rounded edge").optional("16").at_least(1).at_most(10000);
    add_motion_params(s);
    r.add<Typed<kCuttingTool>>(std::move(s));
  }
}

}  // namespace adaptsph::contact
