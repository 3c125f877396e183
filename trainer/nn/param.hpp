#pragma once
// A trainable tensor: its value and the gradient accumulated by backward passes.
#include <string>
#include <vector>

#include "trainer/nn/tensor.hpp"

namespace tdgr::nn {

template <class T>
struct Param {
  std::string name;  // "fc1.weight": used in checkpoints and exports
  Matrix<T> value;
  Matrix<T> grad;

  void resize(Eigen::Index rows, Eigen::Index cols) {
    value.setZero(rows, cols);
    grad.setZero(rows, cols);
  }
  Eigen::Index size() const { return value.size(); }
};

template <class T>
using ParamList = std::vector<Param<T>*>;

template <class T>
inline void zero_grads(const ParamList<T>& params) {
  for (Param<T>* p : params) p->grad.setZero();
}

template <class T>
inline long long count_params(const ParamList<T>& params) {
  long long n = 0;
  for (const Param<T>* p : params) n += p->size();
  return n;
}

}  // namespace tdgr::nn
