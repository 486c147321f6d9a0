// The interface between a transcription and the Gauss-Newton solver: a square or
// underdetermined system F(X) = 0 with a sparse Jacobian whose pattern is fixed for the
// lifetime of the object (declared once, values refilled each evaluation).
#pragma once

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <functional>

namespace sailtraj {

using SparseMatrixd = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

class NonlinearSystem {
 public:
  virtual ~NonlinearSystem() = default;
  virtual int NumVariables() const = 0;
  virtual int NumConstraints() const = 0;
  // The Jacobian's sparsity pattern (values arbitrary), compressed column storage,
  // NumConstraints() x NumVariables(). Must not change between calls.
  virtual const SparseMatrixd& JacobianPattern() const = 0;
  // F(X) into *residual (resized by the caller). Returns false when F cannot be evaluated
  // (non-finite values); the solver reports that, it never throws.
  virtual bool EvaluateResidual(const Eigen::VectorXd& x, Eigen::VectorXd* residual) const = 0;
  // F(X) and the Jacobian values. *jacobian has JacobianPattern()'s structure on entry;
  // only its valuePtr() entries are written, in the pattern's order.
  virtual bool EvaluateJacobian(const Eigen::VectorXd& x, Eigen::VectorXd* residual,
                                SparseMatrixd* jacobian) const = 0;

  // Optional exact second derivatives for an optimiser (solver/nlp_solver.h): the lower
  // triangle (row >= column) of the constraints' part of the Lagrangian's Hessian,
  // sum_i lambda_i d^2 F_i / dX^2. A system that provides it returns its pattern here (lower
  // triangle, NumVariables() square, fixed for the lifetime of the object); nullptr: none.
  virtual const SparseMatrixd* LagrangianHessianPattern() const { return nullptr; }
  // The values into *hessian, which has LagrangianHessianPattern()'s structure on entry (only
  // valuePtr() is written). lambda: NumConstraints() multipliers. False when not provided or
  // not finite.
  virtual bool EvaluateLagrangianHessian(const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                                         SparseMatrixd* hessian) const {
    (void)x, (void)lambda, (void)hessian;
    return false;
  }
};

// Receives one entry of a lower-triangular Hessian: row >= col, value to be added.
using HessianSink = std::function<void(int row, int col, double value)>;

}  // namespace sailtraj
