#include "sailtraj/solver/internal/dogleg_step.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace sailtraj::internal {
namespace {

// The dogleg path of one iteration: the Cauchy step -cauchy g, g = J^T F the gradient of
// 0.5 ||F||^2, then the segment to DX.
struct DoglegPath {
  DoglegPath(const SparseMatrixd& jacobian, const Eigen::VectorXd& f, const Eigen::VectorXd& dx)
      : g(jacobian.transpose() * f), jg(jacobian * g) {
    const double gg = g.squaredNorm(), jgjg = jg.squaredNorm();
    cauchy = jgjg > 0 ? gg / jgjg : 0.0;
    sd_norm = cauchy * std::sqrt(gg);
    gn_norm = dx.norm();
  }

  // The point p of the path with ||p|| = radius (DX when it is shorter) and J p.
  void Point(double radius, const Eigen::VectorXd& dx, const Eigen::VectorXd& jdx,
             Eigen::VectorXd* p, Eigen::VectorXd* jp) const {
    if (gn_norm <= radius) {
      *p = dx;
      *jp = jdx;
    } else if (!(cauchy > 0)) {
      *p = (radius / gn_norm) * dx;
      *jp = (radius / gn_norm) * jdx;
    } else if (sd_norm >= radius) {
      const double scale = radius / sd_norm * cauchy;
      *p = -scale * g;
      *jp = -scale * jg;
    } else {
      // p = sd + tau (dx - sd) with ||p|| = radius, tau in (0, 1).
      const Eigen::VectorXd sd = -cauchy * g;
      const Eigen::VectorXd d = dx - sd;
      const double a = d.squaredNorm(), b = 2.0 * sd.dot(d), c = sd.squaredNorm() - radius * radius;
      const double tau = (-b + std::sqrt(std::max(0.0, b * b - 4.0 * a * c))) / (2.0 * a);
      *p = sd + tau * d;
      *jp = -cauchy * jg + tau * (jdx + cauchy * jg);
    }
  }

  Eigen::VectorXd g, jg;
  double cauchy = 0.0;   // the Cauchy step's t
  double sd_norm = 0.0;  // its length
  double gn_norm = 0.0;  // ||DX||
};

}  // namespace

DoglegStep::Trials DoglegStep::Search(const StepInput& in) {
  const int n = static_cast<int>(in.x.size()), m = static_cast<int>(in.f.size());
  const DoglegPath path(in.jacobian, in.f, in.dx);
  const double f2 = in.f.squaredNorm();
  if (radius_ <= 0.0) radius_ = path.gn_norm;
  Trials best;
  Eigen::VectorXd p(n), jp(m), f_trial(m);
  while (best.evaluations < options_.line_search_max_evaluations) {
    path.Point(radius_, in.dx, in.jdx, &p, &jp);
    const double p_norm = p.norm();
    const double predicted = f2 - (in.f + jp).squaredNorm();
    ++best.evaluations;
    const bool ok = in.system.EvaluateResidual(in.x + p, &f_trial) && f_trial.allFinite();
    const double new2 = ok ? f_trial.squaredNorm() : kInf;
    const double rho = predicted > 0 && std::isfinite(new2) ? (f2 - new2) / predicted : -kInf;
    if (new2 < best.norm2) {
      best.norm2 = new2;
      best.step = p;
      best.f = f_trial;
    }
    if (rho < options_.trust_shrink_below) {
      radius_ = options_.trust_shrink_factor * p_norm;
    } else if (rho > options_.trust_grow_above && p_norm >= 0.99 * radius_) {
      radius_ = std::min(2.0 * radius_, options_.max_trust_radius);
    }
    if (rho > options_.trust_accept_ratio) {
      best.norm2 = new2;
      best.step = p;
      best.f = f_trial;
      break;
    }
  }
  return best;
}

StepResult DoglegStep::Compute(const StepInput& input) {
  best_ = Search(input);
  StepResult result;
  result.evaluations = best_.evaluations;
  result.trust_radius = radius_;
  if (!(best_.norm2 < input.norm * input.norm)) {
    result.failed = true;
    result.restart_may_rescue = true;
    result.failure = std::isfinite(best_.norm2) ? GaussNewtonTermination::kStalled
                                                : GaussNewtonTermination::kNonFinite;
    result.message = "iteration " + std::to_string(input.iteration) + ": no dogleg trial of " +
                     std::to_string(best_.evaluations) + " decreased ||F||_2 (trust radius " +
                     Format("%.3e", radius_) + ")";
  }
  result.alpha = input.step_norm > 0 ? best_.step.norm() / input.step_norm : 0.0;
  result.full_step = result.alpha >= 1.0 - 1e-12;
  result.short_step = result.alpha < options_.alpha_min;
  return result;
}

void DoglegStep::Take(Eigen::VectorXd* x, Eigen::VectorXd* f) const {
  *x += best_.step;
  *f = best_.f;
}

}  // namespace sailtraj::internal
