#include "core/controllers/aftc.hpp"
#include "core/controllers/ctc.hpp"
#include "core/controllers/ntsmc.hpp"

namespace ftclab {

template <int N>
std::unique_ptr<Controller<N>> make_controller(const ControllerParams& params, int n) {
  switch (params.type) {
    case ControllerType::aftc: return std::make_unique<AftcController<N>>(params.aftc, n);
    case ControllerType::ntsmc: return std::make_unique<NtsmcController<N>>(params.ntsmc);
    case ControllerType::ctc: return std::make_unique<CtcController<N>>(params.ctc);
  }
  return nullptr;  // unreachable: every enumerator is handled
}

template std::unique_ptr<Controller<1>> make_controller<1>(const ControllerParams&, int);
template std::unique_ptr<Controller<2>> make_controller<2>(const ControllerParams&, int);
template std::unique_ptr<Controller<3>> make_controller<3>(const ControllerParams&, int);
template std::unique_ptr<Controller<Eigen::Dynamic>> make_controller<Eigen::Dynamic>(const ControllerParams&, int);

}  // namespace ftclab
