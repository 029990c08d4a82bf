#include "agents/dist/logit_normal.h"

#include "agents/dist/categorical.h"
#include "agents/dist/normal.h"

namespace ocean::dist {

template <class T>
Var logit_normal_rsample(Tape<T>& tape, Var mean, Var var, const Matrix<T>& eps, int dim) {
  return group_softmax(tape, normal_rsample(tape, mean, var, eps), dim);
}

template Var logit_normal_rsample<float>(Tape<float>&, Var, Var, const Matrix<float>&, int);
template Var logit_normal_rsample<double>(Tape<double>&, Var, Var, const Matrix<double>&, int);

}  // namespace ocean::dist
