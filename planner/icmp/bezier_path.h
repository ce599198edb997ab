// Path planning of the ICMP planner (paper §3.5.1, eqs. 12–13; docs/design.md, "ICMP planner"
// step 5). Frame: world, x east, y north [m]; headings [rad] counter-clockwise from +x; Bezier
// parameter tau in [0, 1]; curvature [1/m] positive turning left.
//
// Approach segment: the quartic B(tau) = sum_k C(4,k) (1-tau)^(4-k) tau^k P_k with
//   P_0 = ego reference point, P_1 = P_0 + mu h_0 (h_0 the unit ego heading),
//   P_2 free, P_3 = P_c - lambda u with u = (D - P_c)/|D - P_c|, P_4 = P_c,   mu, lambda > 0,
// so the curve leaves along the ego heading and arrives at P_c heading toward D (P_3, P_c, D
// collinear). The control points minimise eq. 13 in squared form
//   J = int_0^1 (w_1 |B'|^2 + w_2 |B''|^2 + w_3 |B'''|^2) dtau,
// a quadratic form in the control points: J = sum_kl Q_kl P_k . P_l with
// Q = sum_r w_r D_r^T G_(4-r) D_r (D_r the r-th difference operator times 4!/(4-r)!, G_m the
// Gram matrix of the degree-m Bernstein basis, G_m[i][j] = C(m,i) C(m,j) / ((2m+1) C(2m,i+j))).
// P is affine in z = (mu, P_2x, P_2y, lambda), so dJ/dz = 0 is a 4x4 linear system (closed form).
//
// Initial curvature (optional): B'(0) = 4 (P_1 - P_0), B''(0) = 12 (P_2 - 2 P_1 + P_0), hence
//   kappa(0) = Cross(B', B'') / |B'|^3 = (3/4) Cross(P_1 - P_0, P_2 - P_1) / |P_1 - P_0|^3
//            = (3/4) Cross(h_0, P_2 - P_0) / mu^2,
// i.e. the lateral offset of P_2 in the ego frame is b = (4/3) kappa_0 mu^2: linear in P_2 for a
// fixed mu. It is imposed exactly by writing P_2 = P_0 + a h_0 + b(mu) n_0 (n_0 = Perp(h_0)); for
// fixed mu the objective is quadratic in (a, lambda) (a 2x2 solve) and mu is found by a 1-D search.
//
// When the closed form has mu <= mu_min, lambda <= lambda_min or |kappa| > kappa_max on the check
// grid, NLopt SLSQP solves the same problem with bounds on mu, lambda and the inequality
// constraints (kappa(tau_i) / kappa_max)^2 <= 1 on a grid, with analytic gradients; the answer is
// re-checked on the fine grid.
//
// Exit segment (design, documented here): a quintic Bezier Q_0..Q_5 from P_c to D with
//   Q_0 = P_c, Q_1 = P_c + alpha u, Q_2 = P_c + (alpha + rho) u + sigma m   (m = Perp(u)),
//   Q_3 = D - (beta + gamma) h_D, Q_4 = D - beta h_D, Q_5 = D             (h_D exit-lane heading),
// with sigma = (5/4) kappa_c alpha^2 so that its curvature at P_c, (4/5) Cross(Q_1 - Q_0, Q_2 -
// Q_1) / |Q_1 - Q_0|^3, equals the approach's end curvature kappa_c: same tangent direction u and
// same curvature at P_c (G2). Q_3, Q_4, Q_5 on the lane line give heading h_D and curvature 0 at D
// (G2 with the straight lane). For fixed alpha the objective (same weights, degree 5) is
// quadratic in (rho, beta, gamma) with beta >= beta_min, gamma >= 0: solved exactly by
// enumerating the active sets of the two bounds; alpha by a 1-D golden-section search.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "common/bezier.h"
#include "common/fields.h"
#include "common/path.h"
#include "common/vec2.h"

namespace turnlab::planner {

struct BezierPathOptions {
  double w_velocity = 1.0;            // [-] w_1, weight of int |B'|^2
  double w_acceleration = 1.0;        // [-] w_2, weight of int |B''|^2
  double w_jerk = 1.0;                // [-] w_3, weight of int |B'''|^2
  double max_curvature = 0.225;       // [1/m] kappa_max (0.9 tan(delta_max) / wheelbase)
  double min_handle_fraction = 0.02;  // [-] mu, lambda >= this times |P_c - P_0|
  int check_samples = 100;            // [-] tau grid for the curvature check of each segment
  int constraint_samples = 40;        // [-] tau grid of the NLopt curvature constraints
  int path_samples = 40;      // [-] samples per segment of the returned Path (~0.4 m on a turn)
  int max_evaluations = 400;  // [-] NLopt evaluation budget per attempt

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"w_velocity", "", "weight of the squared first derivative",
                Range::Closed(0.0, 1000.0)},
      w_velocity);
    v(FieldInfo{"w_acceleration", "", "weight of the squared second derivative",
                Range::Closed(0.0, 1000.0)},
      w_acceleration);
    v(FieldInfo{"w_jerk", "", "weight of the squared third derivative", Range::Closed(0.0, 1000.0)},
      w_jerk);
    v(FieldInfo{"max_curvature", "1/m", "curvature bound of the path",
                Range{0.0, 1.0, true, false}},
      max_curvature);
    v(FieldInfo{"min_handle_fraction", "", "least mu and lambda as a share of |P_c - P_0|",
                Range{0.0, 0.5, true, false}},
      min_handle_fraction);
    v(FieldInfo{"check_samples", "", "tau grid of the curvature check", Range::Closed(10, 10000)},
      check_samples);
    v(FieldInfo{"constraint_samples", "", "tau grid of the optimiser's curvature constraints",
                Range::Closed(4, 1000)},
      constraint_samples);
    v(FieldInfo{"path_samples", "", "samples per segment of the path", Range::Closed(2, 1000)},
      path_samples);
    v(FieldInfo{"max_evaluations", "", "optimiser evaluation budget", Range::Closed(10, 100000)},
      max_evaluations);
  }
  /// Field errors (empty when valid); also rejects all three weights zero.
  std::vector<std::string> Validate() const;
};

struct BezierPathRequest {
  Vec2 start;                               // [m] P_0, ego reference point
  double start_heading = 0.0;               // [rad] ego heading h_0
  Vec2 conflict_point;                      // [m] P_c
  Vec2 destination;                         // [m] D, where the path joins the exit lane
  double exit_heading = 0.0;                // [rad] exit-lane heading at D
  std::optional<double> initial_curvature;  // [1/m] kappa(0) to start with, when given
  std::optional<double> conflict_heading;   // [rad] the tangent u at P_c; default: toward D
};

enum class PathStatus {
  kOk,              // both segments within kappa_max
  kCurvatureBound,  // a path was built but some |kappa| exceeds kappa_max (see message)
  kInfeasible,      // the requested initial curvature itself exceeds kappa_max, or no solve
  kInvalidInput,    // non-finite input, coincident points, invalid options
};
enum class PathMethod {
  kClosedForm,  // 4x4 linear solve (or 2x2 solve + 1-D search in mu with initial curvature)
  kNlopt,       // SLSQP with bounds and curvature constraints
};
const char* ToString(PathStatus s);
const char* ToString(PathMethod m);

struct BezierPathResult {
  PathStatus status = PathStatus::kInvalidInput;
  PathMethod method = PathMethod::kClosedForm;
  BezierCurve approach;                 // quartic P_0..P_4
  BezierCurve exit;                     // quintic Q_0..Q_5 (P_c to D)
  Path path;                            // approach then exit, stations continuous
  double conflict_station = 0.0;        // [m] L_p, station of P_c on `path`
  double mu = 0.0, lambda = 0.0;        // [m] handle lengths of the approach
  double objective = 0.0;               // J of the approach
  double approach_max_curvature = 0.0;  // [1/m] max |kappa| of the approach (check grid)
  double exit_max_curvature = 0.0;      // [1/m] max |kappa| of the exit segment (check grid)
  double max_curvature = 0.0;           // [1/m] the larger of the two
  double conflict_curvature = 0.0;      // [1/m] signed kappa at P_c (both segments)
  int evaluations = 0;                  // objective evaluations of NLopt (0 for the closed form)
  std::string message;
};

/// Plans the approach Bezier to P_c and the exit segment to D (see the header comment).
/// Failure is reported in `status` and `message`, never thrown.
BezierPathResult PlanBezierPath(const BezierPathRequest& request,
                                const BezierPathOptions& options = {});

/// The quadratic-form matrix Q (row-major, (n+1)^2 entries) with J = sum_kl Q_kl P_k . P_l equal
/// to int_0^1 (w_1 |B'|^2 + w_2 |B''|^2 + w_3 |B'''|^2) dtau for a degree-n Bezier.
std::vector<double> BezierEnergyMatrix(int n, double w1, double w2, double w3);
/// J of a curve for the weights (exact, through BezierEnergyMatrix).
double BezierEnergy(const BezierCurve& curve, double w1, double w2, double w3);

namespace internal {

/// The approach problem in its optimiser variables. Free: z = (mu, P_2x, P_2y, lambda). With
/// `pinned_curvature`: z = (mu, a, lambda), P_2 = P_0 + a h_0 + (4/3) kappa_0 mu^2 n_0.
struct ApproachProblem {
  Vec2 p0, h0, pc, u;
  std::optional<double> pinned_curvature;
  std::vector<double> q;  // BezierEnergyMatrix(4, ...)
  int num_vars() const { return pinned_curvature ? 3 : 4; }
  /// P_0..P_4 for z (no allocation; Curve wraps them).
  std::array<Vec2, 5> Controls(const double* z) const;
  BezierCurve Curve(const double* z) const;
};
/// J(z); when grad is non-null writes dJ/dz (num_vars entries).
double ApproachObjective(const ApproachProblem& p, const double* z, double* grad);
/// g_i = (kappa(tau_i) / kappa_max)^2 - 1 for each tau_i; when jac is non-null writes the
/// row-major Jacobian (taus.size() x num_vars).
void ApproachCurvatureConstraints(const ApproachProblem& p, const double* z,
                                  const std::vector<double>& taus, double kappa_max, double* g,
                                  double* jac);
/// B' = sum_k d1[k] P_k and B'' = sum_k d2[k] P_k of a quartic at one tau.
struct QuarticDerivativeWeightsAt {
  double d1[5], d2[5];
};
/// The weights at each of `taus` (computed once for an optimiser's fixed constraint grid).
std::vector<QuarticDerivativeWeightsAt> QuarticDerivativeTable(const std::vector<double>& taus);
/// As above, with the weights of the constraint grid precomputed (identical results).
void ApproachCurvatureConstraints(const ApproachProblem& p, const double* z,
                                  const std::vector<QuarticDerivativeWeightsAt>& weights,
                                  double kappa_max, double* g, double* jac);

}  // namespace internal
}  // namespace turnlab::planner
