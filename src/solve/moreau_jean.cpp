#include "solve/moreau_jean.hpp"

#include "solve/newton.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace polyshear {

namespace {

using Clock = std::chrono::steady_clock;

// Loops over fewer items run on one thread: there a parallel region's start and
// barrier cost more than the loop (and far more on an oversubscribed machine).
constexpr int parallel_threshold = 256;
// Narrow-phase work is split finer than the threads: pair costs differ by 100x
// (touching polyhedra against a cached separating axis), so chunks are dealt out as
// threads free up.
constexpr int detection_chunks = 64;

std::size_t kind_index(ShapeKind kind) { return static_cast<std::size_t>(kind); }

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Mat3 skew(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// q <- exp(phi / 2) q for a world rotation vector phi, renormalised; sin(x/2)/x by
// its Taylor series near 0 so that tiny rotations keep full precision.
Quat rotated(const Quat& orientation, const Vec3& rotation) {
  const double angle = rotation.norm();
  const double half_sine_over_angle =
      angle < 1e-4 ? 0.5 - angle * angle / 48.0 : std::sin(0.5 * angle) / angle;
  const Quat increment(std::cos(0.5 * angle), half_sine_over_angle * rotation.x(),
                       half_sine_over_angle * rotation.y(), half_sine_over_angle * rotation.z());
  return (increment * orientation).normalized();
}

StepOptions resolved(const Scene& scene, StepOptions options) {
  if (!(options.theta >= 0.5 && options.theta <= 1)) throw std::invalid_argument("theta must lie in [0.5, 1]");
  if (!(options.time_step > 0)) throw std::invalid_argument("time step must be positive");
  if (!(options.wall_speed_limit > 0)) throw std::invalid_argument("the wall speed limit must be positive");
  if (!(options.overlap_allowance > 0)) throw std::invalid_argument("the overlap allowance must be positive");
  double smallest_radius = INFINITY;
  for (std::size_t body = 0; body < scene.model.shape.size(); ++body)
    if (scene.model.shape[body] != ShapeKind::plane)
      smallest_radius = std::min(smallest_radius, scene.model.bounding_radius[body]);
  if (!std::isfinite(smallest_radius)) smallest_radius = 0;
  if (options.alert_distance < 0) options.alert_distance = 0.1 * smallest_radius;
  if (options.margin < 0) options.margin = 0.3 * smallest_radius;
  options.polyhedra.overlap_allowance = options.overlap_allowance;
  return options;
}

// A body's smallest dimension, which its overlaps are told against: a sphere's
// diameter, a polyhedron's least width across one of its faces.
double thickness_of(const BodyModel& model, std::size_t body) {
  if (model.shape[body] == ShapeKind::sphere) return 2 * model.radius[body];
  if (model.shape[body] == ShapeKind::polyhedron) return model.hulls[static_cast<std::size_t>(model.hull[body])].thickness;
  return INFINITY;
}

// The projection stops once no point misses its allowance by more than this
// fraction of it; a point beyond by less is no reason to start.
constexpr double projection_close_enough = 0.01;
// Rounds of detection and projection in a step at most (project_overlaps). Four
// held the thin boxes of the extremes table best on nine deposits (docs/extremes.md,
// item 2); more rounds did not do better there.
constexpr int projection_rounds = 4;

}  // namespace

MoreauJean::MoreauJean(Scene& scene, const StepOptions& options)
    : scene_(scene),
      options_(resolved(scene, options)),
      narrow_phases_(scene.model.shape),
      broad_phase_(scene.model, options_.margin) {
  const auto bodies = static_cast<std::size_t>(scene.body_count());
  inverse_mass_.assign(bodies, Mat3::Zero());
  inverse_inertia_.assign(bodies, Mat3::Zero());
  start_velocity_.resize(bodies);
  start_angular_velocity_.resize(bodies);
  thickness_.resize(bodies);
  for (std::size_t body = 0; body < bodies; ++body) thickness_[body] = thickness_of(scene.model, body);
  projection_shift_.assign(bodies, Vec3::Zero());
  projection_rotation_.assign(bodies, Vec3::Zero());
  projection_moved_.assign(bodies, 0);
  // each plane's opposite: the plane whose normal is the reverse of its own
  for (std::size_t body = 0; body < bodies; ++body)
    if (scene.model.shape[body] != ShapeKind::plane)
      particle_reach_ = std::max(particle_reach_, 2 * scene.model.bounding_radius[body]);
  opposite_wall_.assign(bodies, -1);
  for (std::size_t wall = 0; wall < bodies; ++wall)
    for (std::size_t other = 0; other < bodies && scene.model.shape[wall] == ShapeKind::plane; ++other)
      if (other != wall && scene.model.shape[other] == ShapeKind::plane &&
          scene.model.normal[wall].dot(scene.model.normal[other]) < -1 + 1e-9)
        opposite_wall_[wall] = static_cast<int>(other);
}

StepReport MoreauJean::step() {
  const Clock::time_point start = Clock::now();
  start_velocity_ = scene_.state.velocity;
  start_angular_velocity_ = scene_.state.angular_velocity;
  advance_configuration(1 - options_.theta);
  prepare_bodies();
  const double alert_distance = step_alert_distance();
  alert_distance_ = alert_distance;
  const double prepare_seconds = seconds_since(start);

  const Clock::time_point detection_start = Clock::now();
  const long rebuilds = broad_phase_.rebuild_count();
  detect(alert_distance);
  const double detection_seconds = seconds_since(detection_start);

  const Clock::time_point solver_start = Clock::now();
  prepare_rows();
  warm_start();
  nlgs_.gather(rows_, scene_.state, scene_.model.shape, inverse_mass_, inverse_inertia_,
               particle_reach_ + alert_distance);
  StepReport report = solve();
  nlgs_.scatter(rows_, scene_.state);
  if (!report.converged && !rows_.empty() && rows_.size() <= std::size_t(options_.newton_points))
    finish_by_newton(report);
  natural_residual_ = report.natural_residual;
  report.projected_points = project_overlaps(report.projection_work);
  finish_step();
  report.detection_seconds = detection_seconds;
  report.solver_seconds = prepare_seconds + seconds_since(solver_start);
  report.alert_distance = alert_distance;
  report.broad_phase_rebuilt = broad_phase_.rebuild_count() != rebuilds;
  report.step = steps_;
  return report;
}

// q += fraction h v for every moving body, rotations by the exponential map: the
// (1 - theta) h lead of the predicted configuration and the theta h trail of the end.
void MoreauJean::advance_configuration(double fraction) {
  const double length = fraction * options_.time_step;
  BodyState& state = scene_.state;
  const int bodies = scene_.body_count();
#pragma omp parallel for schedule(static) if (bodies >= parallel_threshold)
  for (int body = 0; body < bodies; ++body) {
    const auto b = static_cast<std::size_t>(body);
    const Drive drive = scene_.loading.drive[b];
    if (drive == Drive::fixed) continue;
    state.position[b] += length * state.velocity[b];
    if (drive == Drive::free) state.orientation[b] = rotated(state.orientation[b], length * state.angular_velocity[b]);
  }
}

double MoreauJean::step_alert_distance() const {
  double fastest = 0;
  const BodyState& state = scene_.state;
  for (std::size_t b = 0; b < start_velocity_.size(); ++b) {
    const double reach = scene_.model.bounding_radius[b];
    const double start_speed = start_velocity_[b].norm() + start_angular_velocity_[b].norm() * reach;
    const double free_speed = state.velocity[b].norm() + state.angular_velocity[b].norm() * reach;
    fastest = std::max({fastest, start_speed, free_speed});
  }
  return std::max(options_.alert_distance, 4 * options_.time_step * fastest);
}

// The narrow phase runs over chunks of the pair list in parallel, each chunk into its
// own buffer; joined in chunk order, the points come out in pair order whatever the
// threads, so the solver sees the same rows in the same order. Each pair's memory
// belongs to that pair alone, and the polyhedron routine's scratch is per thread.
void MoreauJean::detect(double alert_distance) {
  const BodyState& state = scene_.state;
  if (broad_phase_.update(state.position, alert_distance)) carry_pair_memory();
  const NarrowPhaseInput input{scene_.model, state.position, state.orientation, alert_distance, options_.polyhedra};
  const std::vector<BodyPair>& pairs = broad_phase_.pairs();
  const int chunks = pairs.size() >= std::size_t(parallel_threshold) ? detection_chunks : 1;
  if (int(chunk_points_.size()) < chunks) chunk_points_.resize(std::size_t(chunks));
#pragma omp parallel for schedule(dynamic) if (chunks > 1)
  for (int chunk = 0; chunk < chunks; ++chunk) {
    std::vector<ContactPoint>& points = chunk_points_[std::size_t(chunk)];
    points.clear();
    ContactPoint found[max_points_per_pair];
    const std::size_t first = pairs.size() * std::size_t(chunk) / std::size_t(chunks);
    const std::size_t last = pairs.size() * std::size_t(chunk + 1) / std::size_t(chunks);
    for (std::size_t k = first; k < last; ++k) {
      const NarrowPhase routine = routine_of(pairs[k]);
      if (routine == nullptr) continue;
      const int count = routine(input, pairs[k].low, pairs[k].high, pair_memory_[k], found);
      points.insert(points.end(), found, found + count);
    }
  }
  contacts_.clear();
  for (int chunk = 0; chunk < chunks; ++chunk)
    contacts_.insert(contacts_.end(), chunk_points_[std::size_t(chunk)].begin(), chunk_points_[std::size_t(chunk)].end());
  for (const BodyPair& pair : pairs) {
    if (routine_of(pair) == nullptr) continue;
    const ShapeKind low_kind = scene_.model.shape[std::size_t(pair.low)];
    const ShapeKind high_kind = scene_.model.shape[std::size_t(pair.high)];
    ++narrow_phase_calls_[kind_index(std::min(low_kind, high_kind))][kind_index(std::max(low_kind, high_kind))];
  }
}

NarrowPhase MoreauJean::routine_of(const BodyPair& pair) const {
  return narrow_phases_.routine(scene_.model.shape[std::size_t(pair.low)], scene_.model.shape[std::size_t(pair.high)]);
}

// After a broad-phase rebuild, each pair kept takes its memory along; both lists
// are sorted by (low, high), so one merge pass does it. The memory only speeds
// detection up (a cached separating axis), never changes its answer, so a resumed
// run that starts with none stays bit-identical.
void MoreauJean::carry_pair_memory() {
  const std::vector<BodyPair>& pairs = broad_phase_.pairs();
  const std::vector<BodyPair>& previous = broad_phase_.previous_pairs();
  auto before = [](const BodyPair& left, const BodyPair& right) {
    return left.low != right.low ? left.low < right.low : left.high < right.high;
  };
  previous_pair_memory_.swap(pair_memory_);
  pair_memory_.assign(pairs.size(), PairMemory{});
  std::size_t old = 0;
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    while (old < previous.size() && before(previous[old], pairs[k])) ++old;
    if (old < previous.size() && !before(pairs[k], previous[old]) && old < previous_pair_memory_.size())
      pair_memory_[k] = previous_pair_memory_[old];
  }
}

// Free velocities, and the inverse masses the contacts see:
//   free body:    M^-1 = I/m,  I^-1 = R diag(1/I_k) R^T, torque adds -omega x (I omega)
//   stress wall:  M^-1 = n n^T / m (1 DOF), pushed by sigma * area along n
//   velocity / fixed wall: prescribed velocity, M^-1 = 0
void MoreauJean::prepare_bodies() {
  const double h = options_.time_step;
  const BodyModel& model = scene_.model;
  const BodyLoading& loading = scene_.loading;
  BodyState& state = scene_.state;
  const int bodies = scene_.body_count();
#pragma omp parallel for schedule(static) if (bodies >= parallel_threshold)
  for (int body = 0; body < bodies; ++body) {
    const auto b = static_cast<std::size_t>(body);
    inverse_mass_[b].setZero();
    inverse_inertia_[b].setZero();
    switch (loading.drive[b]) {
      case Drive::free: {
        const double inverse_mass = 1.0 / model.mass[b];
        const Mat3 rotation = state.orientation[b].toRotationMatrix();
        const Vec3 inverse_moments = model.principal_inertia[b].cwiseInverse();
        inverse_mass_[b] = inverse_mass * Mat3::Identity();
        inverse_inertia_[b] = rotation * inverse_moments.asDiagonal() * rotation.transpose();
        const Vec3 body_omega = rotation.transpose() * state.angular_velocity[b];
        const Vec3 momentum = rotation * model.principal_inertia[b].cwiseProduct(body_omega);
        state.velocity[b] += h * (options_.gravity + inverse_mass * loading.applied_force[b]);
        state.angular_velocity[b] +=
            h * (inverse_inertia_[b] * (loading.applied_torque[b] - state.angular_velocity[b].cross(momentum)));
        break;
      }
      case Drive::stress: {
        const Vec3& normal = model.normal[b];
        const double push = loading.drive_value[b] * wall_area(scene_, state.position, body);
        inverse_mass_[b] = normal * normal.transpose() / model.mass[b];
        state.velocity[b] = (normal.dot(state.velocity[b]) + h * push / model.mass[b]) * normal;
        break;
      }
      case Drive::velocity:
        state.velocity[b] = loading.drive_value[b] * model.normal[b];
        break;
      case Drive::fixed:
        state.velocity[b].setZero();
        break;
    }
  }
  limit_wall_speeds();
}

// The speed limit on stress-driven walls. Two opposite walls are limited together:
// their closing speed s_a + s_b (each inward along its own normal) to twice the
// limit, the excess taken from each in inverse proportion to its mass,
//   ds_a = excess m_b / (m_a + m_b),  ds_b = excess m_a / (m_a + m_b),
// so that the pair's momentum, m_a s_a n_a + m_b s_b n_b with n_b = -n_a, is kept:
// limiting each wall alone would take momentum from the box whenever one wall is
// pushed back while the other closes, and the whole packing would drift with its
// walls, never coming to rest. A wall without a stress-driven opposite is limited
// alone. Contacts only push walls outwards, so the limit holds after the solve too.
void MoreauJean::limit_wall_speeds() {
  const double limit = options_.wall_speed_limit;
  if (!std::isfinite(limit)) return;
  const BodyModel& model = scene_.model;
  const BodyLoading& loading = scene_.loading;
  std::vector<Vec3>& velocity = scene_.state.velocity;
  for (std::size_t wall = 0; wall < opposite_wall_.size(); ++wall) {
    if (loading.drive[wall] != Drive::stress) continue;
    const Vec3& normal = model.normal[wall];
    const int opposite = opposite_wall_[wall];
    const auto o = static_cast<std::size_t>(opposite);
    if (opposite < 0 || loading.drive[o] != Drive::stress) {
      velocity[wall] = std::min(normal.dot(velocity[wall]), limit) * normal;
      continue;
    }
    if (opposite < static_cast<int>(wall)) continue;  // the pair was limited from its first wall
    const double speed = normal.dot(velocity[wall]), opposite_speed = model.normal[o].dot(velocity[o]);
    const double excess = speed + opposite_speed - 2 * limit;
    if (excess <= 0) continue;
    const double total_mass = model.mass[wall] + model.mass[o];
    velocity[wall] = (speed - excess * model.mass[o] / total_mass) * normal;
    velocity[o] = (opposite_speed - excess * model.mass[wall] / total_mass) * model.normal[o];
  }
}

Vec3 MoreauJean::relative_velocity(const ContactRow& row, const std::vector<Vec3>& velocity,
                                   const std::vector<Vec3>& angular_velocity) const {
  const auto a = static_cast<std::size_t>(row.body_a);
  const auto b = static_cast<std::size_t>(row.body_b);
  const Vec3 world = velocity[b] + angular_velocity[b].cross(row.lever_b) - velocity[a] -
                     angular_velocity[a].cross(row.lever_a);
  return row.frame.transpose() * world;
}

// P = F r on body b, -P on body a:  v += M^-1 P,  omega += I^-1 (l x P).
void MoreauJean::apply_impulse(const ContactRow& row, const Vec3& local_impulse) {
  apply_world_impulse(row, row.frame * local_impulse);
}

void MoreauJean::apply_world_impulse(const ContactRow& row, const Vec3& world) {
  const auto a = static_cast<std::size_t>(row.body_a);
  const auto b = static_cast<std::size_t>(row.body_b);
  BodyState& state = scene_.state;
  state.velocity[b] += inverse_mass_[b] * world;
  state.angular_velocity[b] += inverse_inertia_[b] * row.lever_b.cross(world);
  state.velocity[a] -= inverse_mass_[a] * world;
  state.angular_velocity[a] -= inverse_inertia_[a] * row.lever_a.cross(world);
}

void MoreauJean::prepare_rows() {
  const double h = options_.time_step;
  const double theta = options_.theta;
  const BodyState& state = scene_.state;
  const auto count = static_cast<int>(contacts_.size());
  rows_.resize(contacts_.size());
#pragma omp parallel for schedule(static) if (count >= parallel_threshold)
  for (int k = 0; k < count; ++k) {
    const ContactPoint& contact = contacts_[static_cast<std::size_t>(k)];
    ContactRow& row = rows_[static_cast<std::size_t>(k)];
    const auto a = static_cast<std::size_t>(contact.body_a);
    const auto b = static_cast<std::size_t>(contact.body_b);
    row.body_a = contact.body_a;
    row.body_b = contact.body_b;
    row.frame = contact.frame;
    row.lever_a = contact.point - state.position[a];
    row.lever_b = contact.point - state.position[b];
    const Mat3 lever_a = skew(row.lever_a);
    const Mat3 lever_b = skew(row.lever_b);
    const Mat3 mobility = inverse_mass_[a] + inverse_mass_[b] - lever_a * inverse_inertia_[a] * lever_a -
                          lever_b * inverse_inertia_[b] * lever_b;
    const Mat3 delassus = row.frame.transpose() * mobility * row.frame;
    row.local = local_block(0.5 * (delassus + delassus.transpose()));
    const int material_a = scene_.model.material[a];
    const int material_b = scene_.model.material[b];
    row.friction = scene_.materials.friction_between(material_a, material_b);
    const double restitution = scene_.materials.restitution_between(material_a, material_b);
    const double start_normal = relative_velocity(row, start_velocity_, start_angular_velocity_)[0];
    row.free_velocity = relative_velocity(row, state.velocity, state.angular_velocity);
    const double free_normal = row.free_velocity[0];
    const bool closing_with_restitution = restitution > 0 && contact.gap + theta * h * free_normal < 0;
    row.bias = contact.gap > 0 && !closing_with_restitution
                   ? contact.gap / (theta * h)
                   : restitution * std::min(start_normal, 0.0) + (1 - theta) / theta * std::max(start_normal, 0.0);
    row.impulse.setZero();
  }
}

// A point found again starts from its last impulse, turned into its new frame and
// projected on its cone (a new point starts from zero).
Vec3 MoreauJean::carried_impulse(const ContactRow& row, const Vec3& world_impulse) {
  Vec3 impulse = row.frame.transpose() * world_impulse;
  if (row.friction == 0) impulse.tail<2>().setZero();
  return project_on_cone(impulse, row.friction);
}

// Impulses of the contacts that were there last step, matched by identity
// (body pair + feature) in one merge of the two sorted lists, carried in world
// axes so that a rotated tangent frame does not scramble them.
void MoreauJean::warm_start() {
  for_each_carried(previous_contacts_, previous_impulses_, [&](std::size_t k, const Vec3& world_impulse) {
    ContactRow& row = rows_[k];
    row.impulse = carried_impulse(row, world_impulse);
    apply_impulse(row, row.impulse);
  });
}

std::vector<Vec3> MoreauJean::warm_start_impulses(const StepperMemory& before) const {
  std::vector<Vec3> impulses(rows_.size(), Vec3::Zero());
  for_each_carried(before.contacts, before.impulses, [&](std::size_t k, const Vec3& world_impulse) {
    impulses[k] = carried_impulse(rows_[k], world_impulse);
  });
  return impulses;
}

StepReport MoreauJean::solve() {
  StepReport report;
  report.contact_points = static_cast<int>(rows_.size());
  for (const ContactRow& row : rows_) report.unknowns += row.friction == 0 ? 1 : 3;
  const NlgsReport solved = nlgs_.solve(options_.nlgs, trace_);
  report.sweeps = solved.sweeps;
  report.residual = solved.residual;
  report.natural_residual = solved.natural_residual;
  report.converged = solved.converged;
  return report;
}

// Newton from where the sweeps stopped, on the assembled problem (u = W r + q with
// the rows' impulses r: contact_problem). Its answer replaces the sweeps' only where
// it is more accurate; the bodies then take the impulses' difference, dv = M^-1 H dr.
void MoreauJean::finish_by_newton(StepReport& report) {
  const FrictionContactProblem problem = contact_problem();
  Eigen::VectorXd impulses(3 * problem.contacts);
  for (int k = 0; k < problem.contacts; ++k) impulses.segment<3>(3 * k) = rows_[std::size_t(k)].impulse;
  const NewtonResult newton =
      solve_by_newton(problem, NewtonOptions{options_.newton_tolerance, NewtonOptions{}.max_iterations}, impulses);
  report.newton_iterations = newton.iterations;
  if (!(newton.residual.relative_to_one_plus_q < report.natural_residual)) return;
  for (int k = 0; k < problem.contacts; ++k) {
    ContactRow& row = rows_[std::size_t(k)];
    Vec3 solved = impulses.segment<3>(3 * k);
    if (row.friction == 0) solved.tail<2>().setZero();  // frictionless rows carry their normal only
    apply_impulse(row, solved - row.impulse);
    row.impulse = solved;
  }
  report.natural_residual = newton.residual.relative_to_one_plus_q;
  report.converged = newton.converged;
}

// The position projection (the idea of Acary's Moreau-Jean scheme with projection
// onto the constraints, and of Box2D v2's position pass). Point k's gap at the end of
// the step is predicted from the solved velocities, g_e = g_m + theta h u_n^{n+1},
// and it may overlap by a_k = overlap_allowance x the thinner body's thickness. If a
// point overlaps beyond, pseudo-impulses P >= 0 along the normals move the bodies
//   dx = M^-1 n P,  dphi = I^-1 (l x n P)        (velocities untouched)
// which changes the gaps by d = H^T M^-1 H P (the normal part of the Delassus
// operator), so that every point ends within its allowance:
//   g_e,k + d_k >= -a_k,  P_k >= 0,  P_k (g_e,k + d_k + a_k) = 0.
// A point beyond is brought back to its allowance; any other may be closed by the
// move, but only down to it. Projected Gauss-Seidel on P until no point misses by
// more than a hundredth of its allowance, or 100 sweeps; a point beyond by less than
// that is no reason to start. Friction plays no part: the move is no motion, and it
// neither makes nor takes kinetic energy.
// That linear model holds for small moves only: a thin body turned by a tenth of a
// radian brings other features down, and a pair's deepest point may be one the
// step's detection did not give. So the gaps are taken again where the bodies now
// are: the pairs of every body that moved are detected anew, and their points,
// predicted to the step's end by the same velocities, are projected again, until
// none is beyond or `projection_rounds` rounds were made (a Gauss-Newton iteration
// on the true gaps, as Box2D's position pass re-evaluates its separations). Returns
// how many points were beyond at first (0: nothing moved), and sets wall_work to
// sigma A (-n.dx) summed over the stress-driven walls.
int MoreauJean::project_overlaps(double& wall_work) {
  wall_work = 0;
  if (!std::isfinite(options_.overlap_allowance)) return 0;
  const int beyond = projection_points_from_rows();
  if (beyond == 0) return 0;
  solve_projection();
  wall_work += apply_projection();
  for (int round = 1; round < projection_rounds && projection_points_redetected() > 0; ++round) {
    solve_projection();
    wall_work += apply_projection();
  }
  return beyond;
}

// Each point's target: the least gap change d_k that brings its predicted end gap
// within the allowance. Returns how many points are beyond it by more than
// projection_close_enough of the allowance.
int MoreauJean::set_projection_targets() {
  int beyond = 0;
  for (ProjectionPoint& point : projection_points_) {
    point.bound = -point.allowance - point.end_gap;
    point.impulse = 0;
    beyond += point.bound > projection_close_enough * point.allowance;
  }
  return beyond;
}

double MoreauJean::allowance_between(int body_a, int body_b) const {
  return options_.overlap_allowance * std::min(thickness_[std::size_t(body_a)], thickness_[std::size_t(body_b)]);
}

int MoreauJean::projection_points_from_rows() {
  const double lead = options_.theta * options_.time_step;
  const BodyState& state = scene_.state;
  projection_points_.resize(rows_.size());
  for (std::size_t k = 0; k < rows_.size(); ++k) {
    const ContactRow& row = rows_[k];
    ProjectionPoint& point = projection_points_[k];
    point.body_a = row.body_a;
    point.body_b = row.body_b;
    point.normal = row.frame.col(0);
    point.lever_a = row.lever_a;
    point.lever_b = row.lever_b;
    point.stiffness = row.local.delassus(0, 0);
    point.end_gap = contacts_[k].gap + lead * relative_velocity(row, state.velocity, state.angular_velocity)[0];
    point.allowance = allowance_between(row.body_a, row.body_b);
  }
  return set_projection_targets();
}

int MoreauJean::projection_points_redetected() {
  const BodyState& state = scene_.state;
  const NarrowPhaseInput input{scene_.model, state.position, state.orientation, alert_distance_, options_.polyhedra};
  auto moved = [&](int body) { return projection_moved_[std::size_t(body)] != 0; };
  projection_points_.clear();
  ContactPoint found[max_points_per_pair];
  const std::vector<BodyPair>& pairs = broad_phase_.pairs();
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    if (!moved(pairs[k].low) && !moved(pairs[k].high)) continue;
    const NarrowPhase routine = routine_of(pairs[k]);
    if (routine == nullptr) continue;
    PairMemory memory = pair_memory_[k];  // a copy: the step's own detection keeps its cache
    const int count = routine(input, pairs[k].low, pairs[k].high, memory, found);
    for (int m = 0; m < count; ++m) {
      const ContactPoint& contact = found[m];
      const auto a = std::size_t(contact.body_a), b = std::size_t(contact.body_b);
      ProjectionPoint point;
      point.body_a = contact.body_a;
      point.body_b = contact.body_b;
      point.normal = contact.frame.col(0);
      point.lever_a = contact.point - state.position[a];
      point.lever_b = contact.point - state.position[b];
      const Vec3 arm_a = point.lever_a.cross(point.normal), arm_b = point.lever_b.cross(point.normal);
      point.stiffness = point.normal.dot((inverse_mass_[a] + inverse_mass_[b]) * point.normal) +
                        arm_a.dot(inverse_inertia_[a] * arm_a) + arm_b.dot(inverse_inertia_[b] * arm_b);
      const Vec3 approach = state.velocity[b] + state.angular_velocity[b].cross(point.lever_b) - state.velocity[a] -
                            state.angular_velocity[a].cross(point.lever_a);
      point.end_gap = contact.gap + options_.theta * options_.time_step * point.normal.dot(approach);
      point.allowance = allowance_between(contact.body_a, contact.body_b);
      projection_points_.push_back(point);
    }
  }
  return set_projection_targets();
}

void MoreauJean::solve_projection() {
  constexpr int most_sweeps = 100;
  auto gap_change = [&](const ProjectionPoint& point) {
    const auto a = std::size_t(point.body_a), b = std::size_t(point.body_b);
    const Vec3 relative = projection_shift_[b] + projection_rotation_[b].cross(point.lever_b) - projection_shift_[a] -
                          projection_rotation_[a].cross(point.lever_a);
    return point.normal.dot(relative);
  };
  for (int sweep = 0; sweep < most_sweeps; ++sweep) {
    double worst_miss = 0;
    for (ProjectionPoint& point : projection_points_) {
      if (!(point.stiffness > 0)) continue;
      const double miss = point.bound - gap_change(point);
      const double impulse = std::max(0.0, point.impulse + miss / point.stiffness);
      const double added = impulse - point.impulse;
      if (added == 0) continue;
      if (miss > 0) worst_miss = std::max(worst_miss, miss / point.allowance);
      point.impulse = impulse;
      const Vec3 push = added * point.normal;
      const auto a = std::size_t(point.body_a), b = std::size_t(point.body_b);
      projection_shift_[b] += inverse_mass_[b] * push;
      projection_rotation_[b] += inverse_inertia_[b] * point.lever_b.cross(push);
      projection_shift_[a] -= inverse_mass_[a] * push;
      projection_rotation_[a] -= inverse_inertia_[a] * point.lever_a.cross(push);
    }
    if (worst_miss <= projection_close_enough) break;
  }
}

// Moves the bodies by the solved shifts and rotations, marks which moved, and
// returns sigma A (-n.dx) summed over the stress-driven walls.
double MoreauJean::apply_projection() {
  BodyState& state = scene_.state;
  double wall_work = 0;
  for (std::size_t body = 0; body < projection_shift_.size(); ++body) {
    if (scene_.loading.drive[body] == Drive::stress)
      wall_work -= scene_.loading.drive_value[body] * wall_area(scene_, state.position, int(body)) *
                   scene_.model.normal[body].dot(projection_shift_[body]);
  }
  for (std::size_t body = 0; body < projection_shift_.size(); ++body) {
    projection_moved_[body] = !projection_shift_[body].isZero(0) || !projection_rotation_[body].isZero(0);
    state.position[body] += projection_shift_[body];
    if (scene_.loading.drive[body] == Drive::free && !projection_rotation_[body].isZero(0))
      state.orientation[body] = rotated(state.orientation[body], projection_rotation_[body]);
    projection_shift_[body].setZero();
    projection_rotation_[body].setZero();
  }
  return wall_work;
}

void MoreauJean::finish_step() {
  previous_contacts_ = contacts_;
  previous_impulses_.resize(rows_.size());
  for (std::size_t k = 0; k < rows_.size(); ++k) previous_impulses_[k] = rows_[k].frame * rows_[k].impulse;

  advance_configuration(options_.theta);
  time_ += options_.time_step;
  ++steps_;
}

Vec3 MoreauJean::contact_force(int body) const {
  Vec3 force = Vec3::Zero();
  for (const ContactRow& row : rows_) {
    if (row.body_b == body) force += row.frame * row.impulse;
    if (row.body_a == body) force -= row.frame * row.impulse;
  }
  return force / options_.time_step;
}

long MoreauJean::narrow_phase_calls(ShapeKind first, ShapeKind second) const {
  return narrow_phase_calls_[kind_index(std::min(first, second))][kind_index(std::max(first, second))];
}

void MoreauJean::restore(const StepperMemory& memory) {
  time_ = memory.time;
  steps_ = memory.steps;
  previous_contacts_ = memory.contacts;
  previous_impulses_ = memory.impulses;
}

double MoreauJean::largest_overlap() const {
  double overlap = 0;
  for (const ContactPoint& contact : contacts_) overlap = std::max(overlap, -contact.gap);
  return overlap;
}

FrictionContactProblem MoreauJean::contact_problem() const {
  const int points = static_cast<int>(rows_.size());
  FrictionContactProblem problem;
  problem.contacts = points;
  problem.q.resize(3 * points);
  problem.mu.resize(points);
  // which points touch each body that moves under impulses
  std::vector<std::vector<int>> points_on_body(static_cast<std::size_t>(scene_.body_count()));
  for (int k = 0; k < points; ++k) {
    const ContactRow& row = rows_[static_cast<std::size_t>(k)];
    for (int body : {row.body_a, row.body_b})
      if (!inverse_mass_[static_cast<std::size_t>(body)].isZero(0)) points_on_body[static_cast<std::size_t>(body)].push_back(k);
    problem.q.segment<3>(3 * k) = row.free_velocity + Vec3(row.bias, 0, 0);
    problem.mu[k] = row.friction;
  }
  auto side = [](const ContactRow& row, int body, Vec3& lever) {
    lever = row.body_b == body ? row.lever_b : row.lever_a;
    return row.body_b == body ? 1.0 : -1.0;
  };
  std::vector<Eigen::Triplet<double>> entries;
  for (std::size_t body = 0; body < points_on_body.size(); ++body)
    for (int i : points_on_body[body])
      for (int j : points_on_body[body]) {
        const ContactRow& row_i = rows_[static_cast<std::size_t>(i)];
        const ContactRow& row_j = rows_[static_cast<std::size_t>(j)];
        Vec3 lever_i;
        Vec3 lever_j;
        const double sign = side(row_i, static_cast<int>(body), lever_i) * side(row_j, static_cast<int>(body), lever_j);
        const Mat3 mobility = inverse_mass_[body] - skew(lever_i) * inverse_inertia_[body] * skew(lever_j);
        const Mat3 block = sign * row_i.frame.transpose() * mobility * row_j.frame;
        for (int r = 0; r < 3; ++r)
          for (int c = 0; c < 3; ++c) entries.emplace_back(3 * i + r, 3 * j + c, block(r, c));
      }
  problem.W.resize(3 * points, 3 * points);
  problem.W.setFromTriplets(entries.begin(), entries.end());
  return problem;
}

std::uint64_t state_hash(const BodyState& state) {
  std::uint64_t hash = 1469598103934665603ULL;
  auto mix = [&hash](double value) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &value, sizeof bits);
    for (int byte = 0; byte < 8; ++byte) {
      hash ^= (bits >> (8 * byte)) & 0xffU;
      hash *= 1099511628211ULL;
    }
  };
  for (std::size_t body = 0; body < state.position.size(); ++body) {
    for (int axis = 0; axis < 3; ++axis) {
      mix(state.position[body][axis]);
      mix(state.velocity[body][axis]);
      mix(state.angular_velocity[body][axis]);
    }
    for (int k = 0; k < 4; ++k) mix(state.orientation[body].coeffs()[k]);
  }
  return hash;
}

}  // namespace polyshear
