#pragma once
// Moreau-Jean time stepping of a Scene: theta-scheme, velocity-level Signorini
// with gap anticipation and Newton restitution, Coulomb friction, all contacts
// (walls included) solved together by nonlinear Gauss-Seidel.
//
// One step of length h, theta in [0.5, 1]:
//   1. predicted configuration  q_m = q^n + (1 - theta) h v^n   (rotations by the exponential map)
//   2. free velocities  v_free = v^n + h M^-1 (f_ext - omega x I omega), forces taken at q_m
//      (a stress-driven wall gets f = sigma * area(q_m) along its normal, its inward
//      free speed limited by wall_speed_limit, see limit_wall_speeds)
//   3. contact detection at q_m: gaps g_m, frames, lever arms, for every point with
//      g_m <= max(alert distance, 4 h s_max), s_max the largest body surface speed
//      (start or free, |v| + |omega| R): no contact can close within the step unseen
//      unless the contacts themselves quadruple the fastest speed
//   4. v^{n+1} = v_free + M^-1 H r, the contact laws below holding on u = H^T v^{n+1}
//   5. q^{n+1} = q_m + theta h v^{n+1}, after the positions alone have undone the
//      overlaps deeper than the allowance (project_overlaps, below)
// so the gap at the end of the step is g_m + theta h u_n^{n+1}. Normal law, with
// U_n = u_n + b,  U_n >= 0, r_n >= 0, U_n r_n = 0:
//   open, g_m > 0:  b = g_m / (theta h)  the contact may close during the step, no more
//                   (it neither sinks nor stops short of the surface);
//   closed g_m <= 0, or closing with restitution e > 0 (g_m + theta h u_free,n < 0):
//                   b = e min(u_n^n, 0) + (1 - theta)/theta max(u_n^n, 0)
//                   the first term is Newton's impact law on the velocity at the step's
//                   start; the second, for a contact that was opening, asks only
//                   theta u_n^{n+1} + (1 - theta) u_n^n >= 0 (its gap does not close
//                   over the step), so that the contact's work over the step,
//                   r_n (theta u_n^{n+1} + (1 - theta) u_n^n), is never positive:
//                   with u^{n+1} >= 0 alone, the impulse stopping an opening contact
//                   would do the positive work r_n (1 - theta) u_n^n. It vanishes for
//                   theta = 1.
// A resting contact has g_m = 0, u^n = 0, hence u^{n+1} = 0: no sinking, no bounce.
// The velocities never push an overlap apart (that would inject energy); each
// impact at speed u overlaps by (1 - theta) h |u| at most, nothing for theta = 1.
// Thin bodies overlap faster than that: a spinning plate brings edges that were no
// contact point into the other body within one step, and a slowly converging NLGS
// stops on its increment test with points still closing at ~1e-3 m/s. Overlaps
// beyond overlap_allowance are therefore undone at the end of the step by moving
// positions only (project_overlaps); a step without one is untouched.
//
// Nothing is allocated inside step() once the contact and grid-cell counts have
// peaked (vectors keep their capacity).
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <vector>

#include "collide/broad_phase.hpp"
#include "collide/contact_point.hpp"
#include "collide/narrow_phase.hpp"
#include "scene/scene.hpp"
#include "solve/convergence.hpp"
#include "solve/friction_contact.hpp"
#include "solve/nlgs.hpp"

namespace polyshear {

struct StepOptions {
  double time_step = 2e-4;  // s
  double theta = 0.5;       // in [0.5, 1]
  Vec3 gravity = Vec3::Zero();
  // Contact points with gap <= alert distance (raised to 4 h s_max when bodies move
  // fast) enter the solver; the broad phase keeps pairs within alert distance +
  // margin (its Verlet skin). Negative: 0.1 and 0.3 times the smallest particle radius.
  double alert_distance = -1;
  double margin = -1;
  PolyhedronContactOptions polyhedra;  // points per face contact, feature tolerance
  // Largest inward speed of a stress-driven wall (m/s; two opposite ones: half their
  // closing speed, see limit_wall_speeds). A wall driven across a loose
  // packing accelerates without bound, and each impact at speed u overlaps by
  // (1 - theta) h u: the cap bounds the overlap a compaction leaves behind.
  double wall_speed_limit = INFINITY;
  // Overlaps deeper than this fraction of the thinner body's thickness (a sphere's
  // diameter, a polyhedron's least width across a face) are undone by moving
  // positions at the end of the step; INFINITY: never.
  double overlap_allowance = 0.02;
  NlgsOptions nlgs;
  // A step whose sweeps stop at the cap with at most this many contact points is
  // finished by a semismooth Newton on its assembled problem (newton.hpp), to a
  // natural-map residual of newton_tolerance; 0: never. Gauss-Seidel stagnates on
  // some small problems (friction 10) where Newton from its impulses converges in a
  // few iterations; each iteration factors a matrix of W's pattern, so the limit
  // keeps it off large problems.
  int newton_points = 0;
  double newton_tolerance = 1e-8;
};

// What a stepper carries from one step to the next besides the scene: the clock
// and the last step's contact identities and impulses (the warm start). With the
// scene's state it is all a checkpoint needs for a bit-identical resume.
struct StepperMemory {
  double time = 0;
  long steps = 0;
  std::vector<ContactPoint> contacts;  // identities (bodies, feature); the rest is not used
  std::vector<Vec3> impulses;          // [contacts] world axes, on body b
};

struct StepReport {
  long step = 0;
  int contact_points = 0;
  int unknowns = 0;           // of the solver: 3 per frictional point, 1 (normal only) per frictionless one
  double alert_distance = 0;  // the one used this step
  int sweeps = 0;
  double residual = 0;      // the convergence measure after the last sweep
  // fclib's natural-map residual of the returned impulses over 1 + |q| (see
  // natural_map_residual): the accuracy of the step, whatever the sweep method
  double natural_residual = 0;
  bool converged = false;     // the sweeps' test held, or the Newton finish reached its tolerance
  int newton_iterations = 0;  // of the Newton finish (StepOptions::newton_points); 0: none ran
  int projected_points = 0;   // points whose predicted overlap exceeded the allowance (project_overlaps)
  // what the projection's move of the stress-driven walls did against their stress,
  // sigma dV (J): the volume it gave back, which E = kinetic + sigma V counts as a rise
  double projection_work = 0;
  bool broad_phase_rebuilt = false;
  double detection_seconds = 0;
  double solver_seconds = 0;  // free velocities, Delassus blocks, warm start, sweeps, update
};

class MoreauJean {
 public:
  // The scene's bodies must not change while it is stepped (its loading may).
  MoreauJean(Scene& scene, const StepOptions& options);

  StepReport step();

  double time() const { return time_; }
  const StepOptions& options() const { return options_; }
  NlgsOptions& nlgs_options() { return options_.nlgs; }
  void set_gravity(const Vec3& gravity) { options_.gravity = gravity; }
  const std::vector<ContactPoint>& contact_points() const { return contacts_; }
  const std::vector<ContactRow>& contact_rows() const { return rows_; }
  const NarrowPhaseTable& narrow_phases() const { return narrow_phases_; }
  long broad_phase_rebuilds() const { return broad_phase_.rebuild_count(); }
  long broad_phase_pair_count() const { return static_cast<long>(broad_phase_.pairs().size()); }
  // Narrow-phase calls since construction for one unordered pair of shape kinds:
  // shows that a kind absent from the scene is never tested.
  long narrow_phase_calls(ShapeKind first, ShapeKind second) const;
  StepperMemory memory() const { return {time_, steps_, previous_contacts_, previous_impulses_}; }
  void restore(const StepperMemory& memory);

  // Mean contact force on a body over the last step (world, N).
  Vec3 contact_force(int body) const;
  // Largest overlap among the last step's contact points (>= 0, m).
  double largest_overlap() const;

  // The last step's contact problem, assembled (fclib's local form, for checks and
  // for dumping problems): u = W r + q over all points, with
  //   W_ij = sum over the bodies k that points i and j share of
  //          s_ik s_jk F_i^T (M_k^-1 - [l_ik] I_k^-1 [l_jk]) F_j   (s = +1 on body b, -1 on a)
  //   q_i  = free local velocity + b_i e_n,   mu_i = the pair's friction.
  // The rows' impulses solve it to the NLGS tolerance.
  FrictionContactProblem contact_problem() const;
  // The local impulses [contact_rows] the last step's solve started from, if that step
  // began with `before` (its memory()): fclib's guess for contact_problem().
  std::vector<Vec3> warm_start_impulses(const StepperMemory& before) const;

  // The natural-map residual of the last step's problem at its impulses, fclib's
  // measure, computed from the bodies' velocities without assembling W (by Nlgs):
  //   e_i = r_i - proj_K(r_i - (U_i + mu_i |U_t,i| e_n)),  U_i = u_i + b_i e_n,
  //   residual = |e| / (1 + |q|),  q_i = free local velocity + b_i e_n,
  // where u_i is the local relative velocity the bodies have now. It equals
  // natural_map_residual(contact_problem(), impulses).relative_to_one_plus_q.
  double natural_map_residual() const { return natural_residual_; }
  // the row groups the last step's sweeps ran in (1: one, serial; Nlgs::gather)
  int solver_groups() const { return nlgs_.groups(); }

  // Benchmarks: while `trace` is set, every solve appends one point per sweep
  // (it is cleared at each step's start); the residual's own cost is not timed.
  void trace_solves(std::vector<SolveTracePoint>* trace) { trace_ = trace; }

 private:
  void advance_configuration(double fraction);
  double step_alert_distance() const;
  void detect(double alert_distance);
  void carry_pair_memory();
  NarrowPhase routine_of(const BodyPair& pair) const;
  void prepare_bodies();
  void limit_wall_speeds();
  void prepare_rows();
  void warm_start();
  static Vec3 carried_impulse(const ContactRow& row, const Vec3& world_impulse);
  // calls visit(k, impulse) for each current point k found among `contacts` (both
  // sorted by identity), with that point's stored world impulse
  template <class Visit>
  void for_each_carried(const std::vector<ContactPoint>& contacts, const std::vector<Vec3>& impulses,
                        Visit&& visit) const {
    std::size_t previous = 0;
    for (std::size_t k = 0; k < contacts_.size(); ++k) {
      while (previous < contacts.size() && identity_less(contacts[previous], contacts_[k])) ++previous;
      if (previous == contacts.size()) return;
      if (!identity_less(contacts_[k], contacts[previous])) visit(k, impulses[previous]);
    }
  }
  StepReport solve();
  void finish_by_newton(StepReport& report);
  int project_overlaps(double& wall_work);
  int set_projection_targets();
  double allowance_between(int body_a, int body_b) const;
  int projection_points_from_rows();
  int projection_points_redetected();
  void solve_projection();
  double apply_projection();
  void finish_step();

  Vec3 relative_velocity(const ContactRow& row, const std::vector<Vec3>& velocity,
                         const std::vector<Vec3>& angular_velocity) const;
  void apply_impulse(const ContactRow& row, const Vec3& local_impulse);
  void apply_world_impulse(const ContactRow& row, const Vec3& world_impulse);  // P on body b, -P on a

  Scene& scene_;
  StepOptions options_;
  double natural_residual_ = 0;  // of the last step's impulses (natural_map_residual)
  double time_ = 0;
  long steps_ = 0;
  NarrowPhaseTable narrow_phases_;
  // [lower kind][higher kind], one increment per call (the upper triangle is used)
  std::array<std::array<long, shape_kind_count>, shape_kind_count> narrow_phase_calls_{};
  BroadPhase broad_phase_;
  double alert_distance_ = 0;  // this step's
  std::vector<SolveTracePoint>* trace_ = nullptr;

  // per body [bodies]
  std::vector<int> opposite_wall_;     // planes: the plane facing it (reverse normal), else -1
  std::vector<Mat3> inverse_mass_;     // linear: I/m free, n n^T/m stress wall, 0 otherwise
  std::vector<Mat3> inverse_inertia_;  // world, at q_m; 0 unless free
  std::vector<Vec3> start_velocity_;
  std::vector<Vec3> start_angular_velocity_;
  std::vector<double> thickness_;       // sphere diameter, polyhedron's least width across a face; planes infinite
  std::vector<Vec3> projection_shift_;     // project_overlaps: displacement and rotation vector
  std::vector<Vec3> projection_rotation_;
  // per broad-phase pair [pairs]
  std::vector<PairMemory> pair_memory_;
  std::vector<PairMemory> previous_pair_memory_;

  // per chunk of the pair list [chunks]: the points its pairs found, in pair order
  std::vector<std::vector<ContactPoint>> chunk_points_;

  // per contact point [points]
  std::vector<ContactPoint> contacts_;
  std::vector<ContactRow> rows_;
  Nlgs nlgs_;                      // the sweeps, on its own copy of rows and bodies
  double particle_reach_ = 0;      // 2 x the largest bounding radius of a particle
  std::vector<ContactPoint> previous_contacts_;  // last step's identities
  std::vector<Vec3> previous_impulses_;          // last step's impulses, world axes
  // project_overlaps, per point of the round [points of the step's detection in the
  // first round, of the pairs detected anew in the later ones]
  struct ProjectionPoint {
    int body_a = -1, body_b = -1;
    Vec3 normal, lever_a, lever_b;
    double stiffness = 0;  // n . (the Delassus operator) n
    double end_gap = 0;    // predicted from the solved velocities: g_m + theta h u_n
    double allowance = 0;  // the overlap allowed
    double bound = 0;      // the least gap change
    double impulse = 0;    // the pseudo-impulse
  };
  std::vector<ProjectionPoint> projection_points_;
  std::vector<char> projection_moved_;  // [bodies] moved by the last projection round
};

// Deterministic 64-bit hash (FNV-1a) of the bytes of a state, for reproducibility checks.
std::uint64_t state_hash(const BodyState& state);

}  // namespace polyshear
