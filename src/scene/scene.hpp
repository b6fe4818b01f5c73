#pragma once
// Bodies of a contact-dynamics scene, MuJoCo style: a constant model (shapes,
// masses, materials) beside the mutable state that the time stepper advances.
// The state is hot (contiguous arrays read and written every step), the model
// cold (read once per step, or once per run).
#include <array>
#include <cstdint>
#include <vector>

#include "collide/contact_hull.hpp"
#include "math/types.hpp"

namespace polyshear {

// Shape kinds a scene can hold; the narrow phase has one routine per pair of kinds.
enum class ShapeKind : std::uint8_t { sphere, plane, polyhedron };
inline constexpr int shape_kind_count = 3;

// How a body moves. Walls are planes that only ever translate along their normal.
enum class Drive : std::uint8_t {
  free,      // 6 DOF, moved by forces and contacts
  fixed,     // never moves
  velocity,  // a plane moving at a prescribed speed along its normal
  stress,    // a plane with 1 DOF along its normal, pushed by stress * current area
};

// Constant description of the bodies, one entry per body in every array.
struct BodyModel {
  std::vector<ShapeKind> shape;                   // [bodies]
  std::vector<double> radius;                     // [bodies] sphere radius; half the size d = 2 max|vertex| of a polyhedron; 0 for planes
  std::vector<int> hull;                          // [bodies] polyhedra: index into hulls, else -1
  std::vector<ContactHull> hulls;                 // [hulls] body-frame geometry, shared by the polyhedra of one shape and size
  std::vector<Vec3> normal;                       // [bodies] plane normal towards the particles (world), 0 for spheres
  std::vector<double> bounding_radius;            // [bodies] sphere about the centre holding the body, 0 for planes
  std::vector<double> mass;                       // [bodies] kg
  std::vector<Vec3> principal_inertia;            // [bodies] about the principal axes (body frame), kg m^2
  std::vector<int> material;                      // [bodies] index into Materials
  std::vector<std::array<int, 4>> span_walls;     // [bodies] stress walls: the two pairs of opposite walls bounding their face, else -1
};

// Mutable state, one entry per body in every array.
struct BodyState {
  std::vector<Vec3> position;          // [bodies] centre of mass; a point of the plane for walls
  std::vector<Quat> orientation;       // [bodies] body (principal) frame to world, unit
  std::vector<Vec3> velocity;          // [bodies] of the centre of mass, world
  std::vector<Vec3> angular_velocity;  // [bodies] world
};

// Loading that a protocol changes between stages, one entry per body.
struct BodyLoading {
  std::vector<Drive> drive;            // [bodies]
  std::vector<double> drive_value;     // [bodies] speed along the normal (velocity) or compressive stress in Pa (stress)
  std::vector<Vec3> applied_force;     // [bodies] constant force on free bodies, N (gravity is separate)
  std::vector<Vec3> applied_torque;    // [bodies] constant torque on free bodies, N m
};

// Contact laws between materials, symmetric tables [materials][materials] stored flat.
struct Materials {
  int count = 0;
  std::vector<double> friction;     // Coulomb coefficient
  std::vector<double> restitution;  // Newton normal coefficient in [0, 1]
  double friction_between(int a, int b) const { return friction[static_cast<std::size_t>(a * count + b)]; }
  double restitution_between(int a, int b) const { return restitution[static_cast<std::size_t>(a * count + b)]; }
};

struct Scene {
  BodyModel model;
  BodyState state;
  BodyLoading loading;
  Materials materials;
  int body_count() const { return static_cast<int>(model.shape.size()); }
};

// Adds a material; its laws with every material are frictionless and inelastic until set.
int add_material(Scene& scene);
void set_contact_law(Scene& scene, int material_a, int material_b, double friction, double restitution);

// Adds a uniform solid sphere at rest; returns its body id.
int add_sphere(Scene& scene, const Vec3& centre, double radius, double density, int material);

// Adds a convex polyhedron's geometry (body frame: principal axes, centroid at the
// origin, metres); returns its hull id for add_polyhedron.
int add_hull(Scene& scene, ContactHull hull);

// Adds a polyhedron of hull `hull` at rest, its body frame turned by `orientation`;
// `principal_inertia` about the hull's axes, kg m^2.
int add_polyhedron(Scene& scene, int hull, const Vec3& centre, const Quat& orientation, double mass,
                   const Vec3& principal_inertia, int material);

// Adds a fixed plane through `point` whose particles lie on the side of `normal`.
// `mass` only matters once the wall is stress-driven.
int add_wall(Scene& scene, const Vec3& point, const Vec3& normal, double mass, int material);

// Six fixed walls on the faces of the box [lo, hi], in the order x-, x+, y-, y+, z-, z+,
// each knowing the four others that bound its face (for stress driving).
std::array<int, 6> add_box_walls(Scene& scene, const Vec3& lo, const Vec3& hi, double wall_mass, int material);

// Sets how a wall moves: Drive::velocity with a speed along its normal (positive
// moves it towards the particles), Drive::stress with a compressive stress in Pa.
void set_drive(Scene& scene, int wall, Drive drive, double value);

// Current area of a box wall's face, from the positions of the walls bounding it.
double wall_area(const Scene& scene, const std::vector<Vec3>& positions, int wall);

// Mechanical energy of the free bodies: translational + rotational kinetic energy.
double kinetic_energy(const Scene& scene);

}  // namespace polyshear
