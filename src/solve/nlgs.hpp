#pragma once
// The nonlinear Gauss-Seidel of one Moreau-Jean step, on its own copy of what the
// sweeps read and write (Box2D's solver bodies): the rows and the bodies are
// gathered at the step's start, numbered slab by slab across the packing, swept,
// and scattered back.
//
// Threads. The packing is cut into slabs across its longest axis, each at least as
// wide as a contact can reach (2 R_max + the alert distance), so that a contact's
// two particles lie in one slab or in two neighbours, and the rows fall into groups:
//   phase 0, one group per slab s: rows between particles of s, or between one of s
//            and a body that impulses do not move (a fixed or velocity-driven wall);
//   phase 1, one group per seam s|s+1 with s even;  phase 2, the seams with s odd;
//   last, swept alone: the rows on a stress-driven wall (it spans every slab).
// The groups of one phase share no body that moves, so they may run on any threads
// in any order: the bits are those of the sweep group after group, whatever the
// threads. Each group keeps its rows in pair order. Bodies are numbered slab after
// slab, so that a thread's bodies sit together in memory. Fewer rows than a parallel
// loop needs, or a packing too thin for three slabs, make one group in pair order:
// the plain Gauss-Seidel order.
#include <array>
#include <vector>

#include "scene/scene.hpp"
#include "solve/convergence.hpp"
#include "solve/subspace_cg.hpp"

namespace polyshear {

// One contact point as the solver holds it during a step.
struct ContactRow {
  int body_a = -1;
  int body_b = -1;
  Mat3 frame;              // columns n, t1, t2
  Vec3 lever_a;            // contact point - centre of a (q_m)
  Vec3 lever_b;
  LocalBlock local;        // W = F^T (M_a^-1 + M_b^-1 - [l_a] I_a^-1 [l_a] - [l_b] I_b^-1 [l_b]) F, W^-1, rho
  double friction = 0;     // 0: normal unknown only
  double bias = 0;         // b of the normal law
  Vec3 free_velocity;      // local relative velocity without any impulse of this step
  Vec3 impulse;            // (r_n, r_t1, r_t2) over the step, on body b (body a gets the opposite)
};

// What a Gauss-Seidel sweep reads and writes of one row, kept apart from the rest
// (Box2D's hot/cold split): 248 bytes against a ContactRow's 408, so that a sweep
// streams four cache lines a row instead of seven. The coupled solve's W^-1 and
// scaling, the free velocity and NNCG's vectors are the cold part, read by the few
// rows or sweeps that need them.
struct SweepRow {
  int body_a = -1;         // solver bodies
  int body_b = -1;
  double friction = 0;
  double bias = 0;
  Mat3 frame;
  Vec3 lever_a;
  Vec3 lever_b;
  Mat3 delassus;           // W
  Vec3 impulse;
  bool decoupled = false;  // W = diag(W_nn, w, w): the closed-form solve, no W^-1 read
};

// One point of a solve's convergence history (see MoreauJean::trace_solves).
struct SolveTracePoint {
  int sweeps = 0;
  double seconds = 0;           // of sweeping since the first sweep began, the tracing itself left out
  double natural_residual = 0;
};

struct NlgsReport {
  int sweeps = 0;
  double residual = 0;          // the stopping test's measure after the last sweep
  double natural_residual = 0;  // see natural_map_residual
  bool converged = true;
};

class Nlgs {
 public:
  // The step's rows (bodies as scene indices, impulses warm), the bodies' velocities
  // (the warm start applied), positions and shapes, the inverse masses the contacts
  // see (0: impulses do not move the body) and the reach of a contact between two
  // particles.
  void gather(const std::vector<ContactRow>& rows, const BodyState& state, const std::vector<ShapeKind>& shape,
              const std::vector<Mat3>& inverse_mass, const std::vector<Mat3>& inverse_inertia, double reach);
  NlgsReport solve(const NlgsOptions& options, std::vector<SolveTracePoint>* trace);
  // The impulses back into `rows` (the order gathered), the velocities into `state`.
  void scatter(std::vector<ContactRow>& rows, BodyState& state) const;

  // fclib's natural-map residual of the gathered problem at its impulses, over 1 + |q|
  // (MoreauJean::natural_map_residual says the maths).
  double natural_map_residual() const;
  int groups() const { return static_cast<int>(group_start_.size()) - 1; }

 private:
  // NNCG's conjugate step after a sweep, applied to the bodies at once and to each
  // row by the next sweep just before it solves that row (nlgs.cpp)
  struct ConjugateStep {
    bool active = false;   // nncg: the sweeps record dr
    bool pending = false;  // false before the first sweep, and always for gauss_seidel
    bool restart = false;
    double beta = 0;
  };
  // slab_of_ for every body; returns the number of slabs (1: one group)
  int slab_count(const std::vector<ContactRow>& rows, const BodyState& state, const std::vector<ShapeKind>& shape,
                 const std::vector<Mat3>& inverse_mass, double reach);
  int group_of(int slab_a, int slab_b, int slabs) const;
  void order_groups(int groups);
  SweepChange sweep(const ConjugateStep& conjugate, const LocalSolverOptions& local);
  SweepChange sweep_group(int group, const ConjugateStep& conjugate, const LocalSolverOptions& local);
  void prefetch_block(std::size_t k) const;
  void conjugate_bodies(const ConjugateStep& conjugate);
  template <class GroupWork>
  void for_groups_by_phase(const GroupWork& work);  // work(group) on the groups that move bodies
  template <class GroupWork>
  void for_groups(const GroupWork& work);  // work(group) on the groups that only read them
  // work(row) on the group's free rows, in order
  template <class RowWork>
  void for_free_rows(int group, const RowWork& work) const {
    for (int i = free_start_[std::size_t(group)]; i < free_start_[std::size_t(group) + 1]; ++i)
      work(std::size_t(free_rows_[std::size_t(i)]));
  }
  void subspace_step(int iterations);
  SubspaceCurvature conjugate_product(double beta);
  double summed_dots() const;
  Vec3 precondition(std::size_t row, const Vec3& residual) const;
  Vec3 point_velocity(int body, const Vec3& lever) const;
  Vec3 local_velocity(const SweepRow& row) const;
  void push(const SweepRow& row, const Vec3& world_impulse, std::vector<Vec3>& velocity,
            std::vector<Vec3>& angular_velocity) const;  // P on body b, -P on a, into the velocities given
  void apply(const SweepRow& row, const Vec3& world_impulse);  // push into the bodies' velocities

  // per solver body [bodies], numbered slab after slab, then the bodies no slab holds
  std::vector<int> scene_body_;        // its index in the scene
  std::vector<int> solver_body_;       // [scene bodies] its index here
  std::vector<Vec3> velocity_;
  std::vector<Vec3> angular_velocity_;
  std::vector<Mat3> inverse_mass_;
  std::vector<Mat3> inverse_inertia_;
  std::vector<char> moves_;            // impulses move it (its inverse mass is not 0)
  // nncg: the velocities at the last sweep's start, and D = M^-1 H p
  std::vector<Vec3> sweep_start_velocity_;
  std::vector<Vec3> sweep_start_angular_velocity_;
  std::vector<Vec3> direction_velocity_;
  std::vector<Vec3> direction_angular_velocity_;

  // per row [rows], group after group; bodies as solver indices
  std::vector<SweepRow> rows_;
  std::vector<LocalBlock> blocks_;     // the row's W, W^-1 and scaling (the coupled solve's)
  std::vector<Vec3> free_velocity_;
  std::vector<Vec3> sweep_change_;     // nncg: dr of the last sweep
  std::vector<Vec3> direction_;        // nncg: the conjugate direction p
  std::vector<int> source_;            // its index in the gathered rows
  // subspace: each row's free components (1: solved, 0: held), the free rows, the
  // conjugate-gradient vectors, and the body velocity change of a product
  std::vector<Vec3> free_mask_;
  std::vector<int> free_rows_;         // group after group
  std::vector<int> free_start_;        // [groups + 1] each group's first in free_rows_
  // [groups] a pass's sums per group, added in group order (the same bits whatever the threads)
  std::vector<double> group_dots_;
  std::vector<SubspaceCurvature> group_curvatures_;
  std::vector<Vec3> subspace_step_, subspace_residual_, subspace_preconditioned_, subspace_direction_,
      subspace_product_;
  std::vector<Vec3> product_velocity_;
  std::vector<Vec3> product_angular_velocity_;
  // per group [groups + 1]: its first row; phases [4]: their first group (the last
  // phase is the serial group)
  std::vector<int> group_start_;
  std::array<int, 4> phase_start_{};
  std::vector<SweepChange> group_change_;
  // [groups] the order the threads take them in: phase by phase (the serial group
  // last), and over all groups for the passes that only read the bodies
  std::vector<int> phase_order_;
  std::vector<int> read_order_;
  // scratch of gather(), kept for its capacity
  std::vector<int> slab_of_;           // [scene bodies]
  int slab_axis_ = 0;
  std::vector<int> keys_;
  std::vector<int> key_start_;
  std::vector<int> key_next_;
};

}  // namespace polyshear
