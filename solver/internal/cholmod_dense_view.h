// A CHOLMOD dense column that views an Eigen vector's storage (no copy, not owned): the
// right-hand side of CHOLMOD and SuiteSparseQR solves.
#pragma once

#include <cholmod.h>

#include <Eigen/Core>

namespace sailtraj {

inline cholmod_dense DenseColumnView(Eigen::VectorXd* v) {
  cholmod_dense d{};
  d.nrow = v->size();
  d.ncol = 1;
  d.nzmax = v->size();
  d.d = v->size();
  d.x = v->data();
  d.xtype = CHOLMOD_REAL;
  d.dtype = CHOLMOD_DOUBLE;
  return d;
}

}  // namespace sailtraj
