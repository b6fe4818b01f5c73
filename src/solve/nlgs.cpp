#include "solve/nlgs.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace polyshear {

namespace {

using Clock = std::chrono::steady_clock;

// Below this many rows the sweep stays on one thread, in pair order: a parallel
// region's start and barriers would cost more than the rows.
constexpr std::size_t parallel_rows = 256;
constexpr int most_slabs = 64;
// how many rows ahead a sweep fetches a coupled row's block (prefetch_block)
constexpr std::size_t block_lookahead = 3;
// slab_of values of the bodies no slab holds
constexpr int unmoved = -1;      // impulses do not move it: rows on it go with the other body
constexpr int moving_wall = -2;  // a plane impulses move: rows on it are swept alone

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Stable counting sort: order[k] lists the items by key (keys in [0, keys)), and
// start[key] the first position of each key ([keys + 1]).
void sort_by_key(const std::vector<int>& key, int keys, std::vector<int>& start, std::vector<int>& next,
                 std::vector<int>& order) {
  start.assign(std::size_t(keys) + 1, 0);
  for (int k : key) ++start[std::size_t(k) + 1];
  for (int k = 0; k < keys; ++k) start[std::size_t(k) + 1] += start[std::size_t(k)];
  next.assign(start.begin(), start.end() - 1);
  order.resize(key.size());
  for (std::size_t item = 0; item < key.size(); ++item) order[std::size_t(next[std::size_t(key[item])]++)] = int(item);
}

}  // namespace

int Nlgs::slab_count(const std::vector<ContactRow>& rows, const BodyState& state, const std::vector<ShapeKind>& shape,
                     const std::vector<Mat3>& inverse_mass, double reach) {
  const std::size_t bodies = state.position.size();
  slab_of_.assign(bodies, unmoved);
  Vec3 lo = Vec3::Constant(INFINITY), hi = Vec3::Constant(-INFINITY);
  for (std::size_t b = 0; b < bodies; ++b) {
    if (inverse_mass[b].isZero(0)) continue;
    slab_of_[b] = shape[b] == ShapeKind::plane ? moving_wall : 0;
    if (shape[b] == ShapeKind::plane) continue;
    lo = lo.cwiseMin(state.position[b]);
    hi = hi.cwiseMax(state.position[b]);
  }
  if (rows.size() < parallel_rows || !(hi.x() >= lo.x()) || !(reach > 0)) return 1;
  const Vec3 extent = hi - lo;
  extent.maxCoeff(&slab_axis_);
  const int slabs = static_cast<int>(std::min(std::floor(extent[slab_axis_] / reach), double(most_slabs)));
  if (slabs < 3) return 1;
  const double per_length = slabs / extent[slab_axis_];
  for (std::size_t b = 0; b < bodies; ++b)
    if (slab_of_[b] == 0)
      slab_of_[b] = std::clamp(static_cast<int>((state.position[b][slab_axis_] - lo[slab_axis_]) * per_length), 0,
                               slabs - 1);
  return slabs;
}

// The group of a row between bodies of slabs (or unmoved, moving_wall) a and b.
int Nlgs::group_of(int slab_a, int slab_b, int slabs) const {
  if (slabs == 1) return 0;
  const int serial = phase_start_[3];
  if (slab_a == moving_wall || slab_b == moving_wall) return serial;
  if (slab_a == unmoved) return slab_b == unmoved ? serial : slab_b;
  if (slab_b == unmoved || slab_a == slab_b) return slab_a;
  if (std::abs(slab_a - slab_b) > 1) return serial;
  const int first = std::min(slab_a, slab_b);
  return first % 2 == 0 ? phase_start_[1] + first / 2 : phase_start_[2] + first / 2;
}

void Nlgs::gather(const std::vector<ContactRow>& rows, const BodyState& state, const std::vector<ShapeKind>& shape,
                  const std::vector<Mat3>& inverse_mass, const std::vector<Mat3>& inverse_inertia, double reach) {
  const int slabs = slab_count(rows, state, shape, inverse_mass, reach);
  phase_start_ = {0, slabs, slabs + slabs / 2, slabs + slabs / 2 + (slabs - 1) / 2};
  const int groups = slabs == 1 ? 1 : phase_start_[3] + 1;

  // bodies: the particles slab after slab, then the rest, each in scene order
  const std::size_t bodies = state.position.size();
  keys_.resize(bodies);
  for (std::size_t b = 0; b < bodies; ++b) keys_[b] = slab_of_[b] >= 0 ? slab_of_[b] : slabs;
  sort_by_key(keys_, slabs + 1, key_start_, key_next_, scene_body_);
  solver_body_.resize(bodies);
  velocity_.resize(bodies);
  angular_velocity_.resize(bodies);
  inverse_mass_.resize(bodies);
  inverse_inertia_.resize(bodies);
  moves_.resize(bodies);
  for (std::size_t k = 0; k < bodies; ++k) {
    const auto b = std::size_t(scene_body_[k]);
    solver_body_[b] = int(k);
    velocity_[k] = state.velocity[b];
    angular_velocity_[k] = state.angular_velocity[b];
    inverse_mass_[k] = inverse_mass[b];
    inverse_inertia_[k] = inverse_inertia[b];
    moves_[k] = !inverse_mass[b].isZero(0);
  }

  // rows: group after group, each in pair order
  keys_.resize(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k)
    keys_[k] = group_of(slab_of_[std::size_t(rows[k].body_a)], slab_of_[std::size_t(rows[k].body_b)], slabs);
  sort_by_key(keys_, groups, group_start_, key_next_, source_);
  rows_.resize(rows.size());
  blocks_.resize(rows.size());
  free_velocity_.resize(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const ContactRow& source = rows[std::size_t(source_[k])];
    SweepRow& row = rows_[k];
    row.body_a = solver_body_[std::size_t(source.body_a)];
    row.body_b = solver_body_[std::size_t(source.body_b)];
    row.friction = source.friction;
    row.bias = source.bias;
    row.frame = source.frame;
    row.lever_a = source.lever_a;
    row.lever_b = source.lever_b;
    row.delassus = source.local.delassus;
    row.impulse = source.impulse;
    row.decoupled = source.local.decoupled;
    blocks_[k] = source.local;
    free_velocity_[k] = source.free_velocity;
  }
  group_change_.resize(std::size_t(groups));
  order_groups(groups);
}

// The threads take groups as they come free, so a large group taken last leaves the
// other thread idle: each phase, and the read-only passes over all groups, start from
// the largest (any order of one phase's groups gives the same bits).
void Nlgs::order_groups(int groups) {
  const auto rows_of = [&](int group) {
    return group_start_[std::size_t(group) + 1] - group_start_[std::size_t(group)];
  };
  const auto largest_first = [&](std::vector<int>::iterator first, std::vector<int>::iterator last) {
    std::stable_sort(first, last, [&](int a, int b) { return rows_of(a) > rows_of(b); });
  };
  phase_order_.resize(std::size_t(groups));
  for (int group = 0; group < groups; ++group) phase_order_[std::size_t(group)] = group;
  read_order_ = phase_order_;
  if (groups == 1) return;
  for (int phase = 0; phase < 3; ++phase)
    largest_first(phase_order_.begin() + phase_start_[std::size_t(phase)],
                  phase_order_.begin() + phase_start_[std::size_t(phase) + 1]);
  largest_first(read_order_.begin(), read_order_.end());
}

void Nlgs::scatter(std::vector<ContactRow>& rows, BodyState& state) const {
  for (std::size_t k = 0; k < rows_.size(); ++k) rows[std::size_t(source_[k])].impulse = rows_[k].impulse;
  for (std::size_t k = 0; k < velocity_.size(); ++k) {
    if (!moves_[k]) continue;
    state.velocity[std::size_t(scene_body_[k])] = velocity_[k];
    state.angular_velocity[std::size_t(scene_body_[k])] = angular_velocity_[k];
  }
}

namespace {

// v + w x l at a body's point, for the velocities given
Vec3 velocity_at(const std::vector<Vec3>& velocity, const std::vector<Vec3>& angular_velocity, int body,
                 const Vec3& lever) {
  const auto b = static_cast<std::size_t>(body);
  return velocity[b] + angular_velocity[b].cross(lever);
}

// F^T (v_b + w_b x l_b - v_a - w_a x l_a): the row's relative velocity in its frame
Vec3 relative_velocity(const SweepRow& row, const std::vector<Vec3>& velocity,
                       const std::vector<Vec3>& angular_velocity) {
  return row.frame.transpose() * (velocity_at(velocity, angular_velocity, row.body_b, row.lever_b) -
                                  velocity_at(velocity, angular_velocity, row.body_a, row.lever_a));
}

}  // namespace

Vec3 Nlgs::point_velocity(int body, const Vec3& lever) const {
  return velocity_at(velocity_, angular_velocity_, body, lever);
}

// U = F^T (v_b + w_b x l_b - v_a - w_a x l_a) + b e_n, at the bodies' velocities now
Vec3 Nlgs::local_velocity(const SweepRow& row) const {
  Vec3 velocity = relative_velocity(row, velocity_, angular_velocity_);
  velocity[0] += row.bias;
  return velocity;
}

// P = F r on body b, -P on body a:  v += M^-1 P,  omega += I^-1 (l x P), into the
// given velocities; a body impulses do not move is left alone (threads share the walls).
void Nlgs::push(const SweepRow& row, const Vec3& world, std::vector<Vec3>& velocity,
                std::vector<Vec3>& angular_velocity) const {
  const auto a = static_cast<std::size_t>(row.body_a);
  const auto b = static_cast<std::size_t>(row.body_b);
  if (moves_[b]) {
    velocity[b] += inverse_mass_[b] * world;
    angular_velocity[b] += inverse_inertia_[b] * row.lever_b.cross(world);
  }
  if (moves_[a]) {
    velocity[a] -= inverse_mass_[a] * world;
    angular_velocity[a] -= inverse_inertia_[a] * row.lever_a.cross(world);
  }
}

void Nlgs::apply(const SweepRow& row, const Vec3& world) { push(row, world, velocity_, angular_velocity_); }

// The sweeps, until the stopping test holds or the cap: each one a Gauss-Seidel pass
// over the rows, then with nncg the conjugate step. The test is taken on the
// Gauss-Seidel change alone, and a step ends on a sweep, with every impulse in its
// cone.
NlgsReport Nlgs::solve(const NlgsOptions& options, std::vector<SolveTracePoint>* trace) {
  const bool conjugate_gradients = options.method == SweepMethod::nncg;
  const int subspace_every = effective_subspace_every(options);
  NlgsReport report;
  if (trace != nullptr) trace->clear();
  if (rows_.empty()) return report;
  if (conjugate_gradients) {
    sweep_change_.assign(rows_.size(), Vec3::Zero());
    direction_.assign(rows_.size(), Vec3::Zero());
    sweep_start_velocity_ = velocity_;
    sweep_start_angular_velocity_ = angular_velocity_;
    direction_velocity_.assign(velocity_.size(), Vec3::Zero());
    direction_angular_velocity_.assign(velocity_.size(), Vec3::Zero());
  }
  report.converged = false;
  ConjugateStep conjugate;
  conjugate.active = conjugate_gradients;
  double previous_change = 0;
  double traced_seconds = 0;
  Clock::time_point sweeps_start = Clock::now();
  for (int sweep_count = 1; sweep_count <= options.max_sweeps; ++sweep_count) {
    const SweepChange change = sweep(conjugate, options.local);
    report.sweeps = sweep_count;
    report.residual = change.value(options.norm);
    if (trace != nullptr) {
      traced_seconds += seconds_since(sweeps_start);
      trace->push_back({sweep_count, traced_seconds, natural_map_residual()});
      sweeps_start = Clock::now();
    }
    if (report.residual <= options.tolerance) {
      report.converged = true;
      break;
    }
    if (subspace_every > 0 && sweep_count % subspace_every == 0 &&
        sweep_count < options.max_sweeps)
      subspace_step(options.subspace_iterations);
    if (conjugate_gradients && sweep_count < options.max_sweeps) {
      const double change_squared = change.change_squared();
      conjugate.pending = true;
      conjugate.beta = previous_change > 0 ? change_squared / previous_change : 0;
      conjugate.restart = conjugate.beta > 1;
      conjugate_bodies(conjugate);
      previous_change = change_squared;
    }
  }
  report.natural_residual = natural_map_residual();
  return report;
}

// NNCG (Silcowitz, Niebe & Erleben 2010). A sweep maps r_k to r_k + dr_k, so -dr_k
// is a preconditioned gradient of the problem, and successive sweeps are combined as
// Fletcher-Reeves combines gradients:
//   beta_k = |dr_k|^2 / |dr_{k-1}|^2    (each contact's W norm, as the stopping test)
//   beta_k <= 1:  r += beta_k p_{k-1},  p_k = beta_k p_{k-1} + dr_k
//   beta_k > 1:   the sweeps stopped shrinking: restart, p_k = 0
// (p_1 = dr_1). Applied to the rows, that step would cost one more pass over them
// per sweep; but its velocity change is M^-1 H (beta p) = beta D with D = M^-1 H p
// per body, and D follows p: D_k = beta_k D_{k-1} + M^-1 H dr_k, the last term
// being what sweep k changed the velocities by. So the bodies take the step here,
// at once, and each row its part r += beta p, p = beta p + dr just before the next
// sweep solves it (sweep_group), the velocities it reads already stepped. The step
// may leave an impulse outside its cone; the row's solve projects it back.
void Nlgs::conjugate_bodies(const ConjugateStep& conjugate) {
  // serial: once per sweep, a parallel region's start and barrier cost more than the loop
  for (std::size_t b = 0; b < velocity_.size(); ++b) {
    if (!moves_[b]) continue;
    const Vec3 swept = velocity_[b] - sweep_start_velocity_[b];
    const Vec3 swept_angular = angular_velocity_[b] - sweep_start_angular_velocity_[b];
    if (conjugate.restart) {
      direction_velocity_[b].setZero();
      direction_angular_velocity_[b].setZero();
    } else {
      velocity_[b] += conjugate.beta * direction_velocity_[b];
      angular_velocity_[b] += conjugate.beta * direction_angular_velocity_[b];
      direction_velocity_[b] = conjugate.beta * direction_velocity_[b] + swept;
      direction_angular_velocity_[b] = conjugate.beta * direction_angular_velocity_[b] + swept_angular;
    }
    sweep_start_velocity_[b] = velocity_[b];
    sweep_start_angular_velocity_[b] = angular_velocity_[b];
  }
}

// Work on every group that moves bodies: phase after phase, the groups of a phase
// (no two share a moving body) on the threads, largest first, then the serial group.
template <class GroupWork>
void Nlgs::for_groups_by_phase(const GroupWork& work) {
  const int groups = this->groups();
  if (groups == 1) {
    work(0);
    return;
  }
#pragma omp parallel
  {
    for (int phase = 0; phase < 3; ++phase) {
#pragma omp for schedule(dynamic, 1)
      for (int index = phase_start_[std::size_t(phase)]; index < phase_start_[std::size_t(phase) + 1]; ++index)
        work(phase_order_[std::size_t(index)]);
    }
#pragma omp single
    work(groups - 1);
  }
}

// Work on every group that only reads the bodies: all groups at once.
template <class GroupWork>
void Nlgs::for_groups(const GroupWork& work) {
  const int groups = this->groups();
#pragma omp parallel for schedule(dynamic, 1) if (groups > 1)
  for (int index = 0; index < groups; ++index) work(read_order_[std::size_t(index)]);
}

// The groups on the threads, the stopping test's sums merged in group order.
SweepChange Nlgs::sweep(const ConjugateStep& conjugate, const LocalSolverOptions& local) {
  for_groups_by_phase([&](int group) { group_change_[std::size_t(group)] = sweep_group(group, conjugate, local); });
  SweepChange change;
  for (const SweepChange& group_change : group_change_) change.absorb(group_change);
  return change;
}

// A coupled row's solve reads its cold block (W^-1 and the scaling: 168 bytes, up to
// four cache lines, apart from the row); asked for a few rows ahead, it has arrived when the row comes
// (on 2 000 polyhedra the sweep waited on it). A decoupled row never reads its block.
void Nlgs::prefetch_block(std::size_t k) const {
  if (rows_[k].decoupled) return;
  const char* block = reinterpret_cast<const char*>(&blocks_[k]);
  for (std::size_t offset = 0; offset < sizeof(LocalBlock); offset += 64) __builtin_prefetch(block + offset);
  __builtin_prefetch(block + sizeof(LocalBlock) - 1);
}

// One Gauss-Seidel pass over a group: each row solved exactly with the others
// frozen, from the velocity the bodies have now minus its own impulse's part,
//   U = F^T (v_b + w_b x l_b - v_a - w_a x l_a) - W r + b e_n,
// and the change applied to both bodies at once. A pending conjugate step first
// takes the row's share (conjugate_bodies).
SweepChange Nlgs::sweep_group(int group, const ConjugateStep& conjugate, const LocalSolverOptions& local) {
  SweepChange change;
  const auto first = static_cast<std::size_t>(group_start_[std::size_t(group)]);
  const auto last = static_cast<std::size_t>(group_start_[std::size_t(group) + 1]);
  for (std::size_t k = first; k < last; ++k) {
    SweepRow& row = rows_[k];
    if (k + block_lookahead < last) prefetch_block(k + block_lookahead);
    if (conjugate.pending) {
      if (conjugate.restart) {
        direction_[k].setZero();
      } else {
        const Vec3 push = conjugate.beta * direction_[k];
        row.impulse += push;
        direction_[k] = push + sweep_change_[k];
      }
    }
    const Vec3 point_a = point_velocity(row.body_a, row.lever_a);
    const Vec3 point_b = point_velocity(row.body_b, row.lever_b);
    // the stopping test's rounding scale, formed only for rows that reach the test's sums
    const auto velocity_scale_squared = [&] { return point_a.squaredNorm() + point_b.squaredNorm(); };
    const Mat3& delassus = row.delassus;
    if (row.friction == 0) {
      // the normal unknown only: neither tangential velocity nor tangential impulse is formed
      const Vec3 normal_axis = row.frame.col(0);
      const double normal_velocity = normal_axis.dot(point_b - point_a);
      const double normal =
          solve_normal_contact(delassus(0, 0), normal_velocity - delassus(0, 0) * row.impulse[0] + row.bias);
      const double difference = normal - row.impulse[0];
      if (difference != 0) apply(row, difference * normal_axis);
      change.add_normal(difference, normal, delassus(0, 0), velocity_scale_squared());
      row.impulse[0] = normal;
      if (conjugate.active) sweep_change_[k] = Vec3(difference, 0, 0);
    } else {
      // W r and W dr serve the local velocity and the stopping test's sums alike
      const Vec3 velocity = row.frame.transpose() * (point_b - point_a);
      // most rows of a dense packing are points apart that stay apart: no impulse
      // before or after, nothing to apply or add but the count (and +0 for a -0,
      // as the local solve writes)
      if (row.impulse.isZero(0) && velocity[0] + row.bias >= 0) {
        row.impulse.setZero();
        change.add_unchanged();
        if (conjugate.active) sweep_change_[k].setZero();
        continue;
      }
      const Vec3 w_impulse = delassus * row.impulse;
      Vec3 local_velocity = velocity - w_impulse;
      local_velocity[0] += row.bias;
      Vec3 impulse = row.impulse;
      if (row.decoupled)
        impulse = solve_decoupled_contact(delassus, local_velocity, row.friction);
      else
        solve_coulomb_contact(blocks_[k], local_velocity, row.friction, local, impulse);
      const Vec3 difference = impulse - row.impulse;
      if (!difference.isZero(0)) apply(row, row.frame * difference);
      const Vec3 w_difference = delassus * difference;
      change.add_products(difference.dot(w_difference), impulse.dot(w_impulse + w_difference), delassus(0, 0),
                          velocity_scale_squared());
      row.impulse = impulse;
      if (conjugate.active) sweep_change_[k] = difference;
    }
  }
  return change;
}

// Subspace minimisation (after Silcowitz, Niebe & Erleben's PGS-SM, 2010). The
// sweeps settle which contacts are open, slide or stick. At the solution a sticking
// contact has its whole local velocity U = u + b e_n at 0, and a closed one that
// slides (or has no friction) its normal part U_n. On that free set F (sticking:
// all three components; sliding or frictionless: the normal, its tangential impulse
// held), with every other impulse held, the impulses solve the linear
//   W_FF dr_F = -U_F,
// W = H M^-1 H^T symmetric positive semi-definite (redundant points of a face make
// it singular, and consistent), so conjugate gradients carry a correction across
// the packing in O(sqrt(cond W)) products where a sweep carries it one contact
// further: preconditioned by each row's own block (W_kk on its free components),
// each product one pass over the free rows into the bodies and one back. The result
// r + dr is projected on each cone and the bodies moved by what changed. That raises
// the natural-map residual at once (contacts whose state the step changed), and the
// sweeps that follow repair it locally, which a sweep does fast; what the step
// removed is the smooth, packing-wide part, which sweeps remove slowly.
void Nlgs::subspace_step(int iterations) {
  // the free set, and each group's first free row (free_rows_ keeps the group order)
  const int groups = this->groups();
  free_mask_.assign(rows_.size(), Vec3::Zero());
  free_rows_.clear();
  free_start_.assign(std::size_t(groups) + 1, 0);
  for (int group = 0; group < groups; ++group) {
    free_start_[std::size_t(group)] = int(free_rows_.size());
    for (int k = group_start_[std::size_t(group)]; k < group_start_[std::size_t(group) + 1]; ++k) {
      const SweepRow& row = rows_[std::size_t(k)];
      const Vec3 free = free_components(row.impulse, row.friction);
      if (free[0] == 0) continue;
      free_mask_[std::size_t(k)] = free;
      free_rows_.push_back(k);
    }
  }
  free_start_[std::size_t(groups)] = int(free_rows_.size());
  if (free_rows_.empty()) return;
  // dr and p accumulate from 0; r, z and W p are written on the free rows before they are read
  const std::size_t rows = rows_.size();
  subspace_step_.assign(rows, Vec3::Zero());
  subspace_direction_.assign(rows, Vec3::Zero());
  subspace_residual_.resize(rows);
  subspace_preconditioned_.resize(rows);
  subspace_product_.resize(rows);
  group_dots_.resize(std::size_t(groups));
  group_curvatures_.resize(std::size_t(groups));
  // the residual -U_F and its preconditioned form z
  for_groups([&](int group) {
    double dot = 0;
    for_free_rows(group, [&](std::size_t k) {
      subspace_residual_[k] = -free_mask_[k].cwiseProduct(local_velocity(rows_[k]));
      subspace_preconditioned_[k] = precondition(k, subspace_residual_[k]);
      dot += subspace_residual_[k].dot(subspace_preconditioned_[k]);
    });
    group_dots_[std::size_t(group)] = dot;
  });
  // conjugate gradients (subspace_cg.hpp), each pass on the threads group by group
  const auto take_step = [&](double alpha) {
    for_groups([&](int group) {
      double dot = 0;
      for_free_rows(group, [&](std::size_t k) {
        subspace_step_[k] += alpha * subspace_direction_[k];
        subspace_residual_[k] -= alpha * subspace_product_[k];
        subspace_preconditioned_[k] = precondition(k, subspace_residual_[k]);
        dot += subspace_residual_[k].dot(subspace_preconditioned_[k]);
      });
      group_dots_[std::size_t(group)] = dot;
    });
    return summed_dots();
  };
  subspace_conjugate_gradients(
      iterations, summed_dots(), [&](double beta) { return conjugate_product(beta); }, take_step);
  // project, and move the bodies by what changed
  for_groups_by_phase([&](int group) {
    for_free_rows(group, [&](std::size_t k) {
      SweepRow& row = rows_[k];
      const Vec3 projected = project_on_cone(row.impulse + subspace_step_[k], row.friction);
      subspace_step_[k] = projected - row.impulse;
      if (!subspace_step_[k].isZero(0)) apply(row, row.frame * subspace_step_[k]);
      row.impulse = projected;
    });
  });
}

// The next direction p = z + beta p, and its product q = W p on the free components
// of the free rows (the bodies' velocity change M^-1 H p, then each row's local part
// of it), with p^T q and p^T diag(W_kk) p (what p would cost if its rows did not
// interact), each in one pass.
SubspaceCurvature Nlgs::conjugate_product(double beta) {
  product_velocity_.assign(velocity_.size(), Vec3::Zero());
  product_angular_velocity_.assign(velocity_.size(), Vec3::Zero());
  for_groups_by_phase([&](int group) {
    for_free_rows(group, [&](std::size_t k) {
      const SweepRow& row = rows_[k];
      subspace_direction_[k] = subspace_preconditioned_[k] + beta * subspace_direction_[k];
      push(row, row.frame * subspace_direction_[k], product_velocity_, product_angular_velocity_);
    });
  });
  for_groups([&](int group) {
    SubspaceCurvature curvature;
    for_free_rows(group, [&](std::size_t k) {
      const SweepRow& row = rows_[k];
      subspace_product_[k] =
          free_mask_[k].cwiseProduct(relative_velocity(row, product_velocity_, product_angular_velocity_));
      const Vec3& direction = subspace_direction_[k];
      curvature.along += direction.dot(subspace_product_[k]);
      curvature.own += direction.dot(free_mask_[k].cwiseProduct(row.delassus * direction));
    });
    group_curvatures_[std::size_t(group)] = curvature;
  });
  SubspaceCurvature sum;
  for (const SubspaceCurvature& group : group_curvatures_) {
    sum.along += group.along;
    sum.own += group.own;
  }
  return sum;
}

double Nlgs::summed_dots() const {
  double sum = 0;
  for (double group : group_dots_) sum += group;
  return sum;
}

// The row's own block inverted on its free components: W_kk^-1 for a sticking
// contact, 1 / W_nn for a frictionless one.
Vec3 Nlgs::precondition(std::size_t k, const Vec3& residual) const {
  return precondition_free_components(blocks_[k], free_mask_[k][1] != 0, residual);
}

double Nlgs::natural_map_residual() const {
  double error_squared = 0;
  double free_squared = 0;
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const SweepRow& row = rows_[k];
    error_squared += natural_map(row.impulse, local_velocity(row), row.friction).squaredNorm();
    Vec3 free = free_velocity_[k];
    free[0] += row.bias;
    free_squared += free.squaredNorm();
  }
  return std::sqrt(error_squared) / (1 + std::sqrt(free_squared));
}

}  // namespace polyshear
