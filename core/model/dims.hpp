// Compile-time sizes for the time-step kernels. N is the number of links
// (1, 2, 3, ...) or Eigen::Dynamic; the Dynamic case still uses fixed maximum
// sizes (kMaxLinks), so no kernel allocates on the heap.
#pragma once

#include <Eigen/Core>

#include "core/model/max_links.hpp"

namespace ftclab {

template <int N>
struct Dims {
  static constexpr bool kDynamic = (N == Eigen::Dynamic);
  static constexpr int Q = kDynamic ? Eigen::Dynamic : N + 1;  // base + joints
  static constexpr int MaxN = kDynamic ? kMaxLinks : N;
  static constexpr int MaxQ = MaxN + 1;

  using VecN = Eigen::Matrix<double, N, 1, 0, MaxN, 1>;
  using VecQ = Eigen::Matrix<double, Q, 1, 0, MaxQ, 1>;
  using MatN = Eigen::Matrix<double, N, N, 0, MaxN, MaxN>;
  using MatQ = Eigen::Matrix<double, Q, Q, 0, MaxQ, MaxQ>;
};

// Calls f.template operator()<N>() with N fixed for the common small robots and
// Eigen::Dynamic otherwise.
template <class F>
decltype(auto) dispatch_links(int n, F&& f) {
  switch (n) {
    case 1: return f.template operator()<1>();
    case 2: return f.template operator()<2>();
    case 3: return f.template operator()<3>();
    default: return f.template operator()<Eigen::Dynamic>();
  }
}

}  // namespace ftclab

// Explicit instantiation of a class template for every size dispatch_links uses.
#define FTCLAB_INSTANTIATE_FOR_LINKS(Template) \
  template class Template<1>;                  \
  template class Template<2>;                  \
  template class Template<3>;                  \
  template class Template<Eigen::Dynamic>;
