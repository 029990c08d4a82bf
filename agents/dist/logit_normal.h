#pragma once
// Logit-normal (logistic normal) distributions: a diagonal Gaussian in logit space mapped onto
// the simplex by a softmax over each group of `dim` columns, as OCEAN's code does (dim Gaussian
// coordinates per dim-simplex: over-parameterised by one, but symmetric in the components).
// Densities and KLs are taken in the Gaussian space (dist/normal.h), where they are exact.

#include "agents/nn/tape.h"

namespace ocean::dist {

using nn::Matrix;
using nn::Tape;
using nn::Var;

/// OCEAN's logit-normal prior N(0, 2.5): 2.5 is a variance. OCEAN's code builds the prior as
/// Normal(0, sqrt(var)) and resets posteriors to variance `var` (REFERENCE.md section 3).
inline constexpr double kLogitNormalPriorVar = 2.5;

/// z = softmax(mean + sqrt(var) * eps) per group (REFERENCE.md section 3): mean, var and the
/// fixed standard normal noise eps (R, G * dim) -> z (R, G * dim).
template <class T>
Var logit_normal_rsample(Tape<T>& tape, Var mean, Var var, const Matrix<T>& eps, int dim);

}  // namespace ocean::dist
