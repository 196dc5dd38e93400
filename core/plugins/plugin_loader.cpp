#include "core/plugins/plugin_loader.hpp"

#include <dlfcn.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "core/controllers/law_states.hpp"
#include "core/controllers/registry.hpp"
#include "core/model/max_links.hpp"
#include "core/util/error.hpp"
#include "ftclab/controller_plugin.h"
#include "core/util/number_text.hpp"

namespace ftclab {
namespace {


// A plugin controller as a law: the ABI's row-major matrices and plain arrays
// are filled from the simulator's Eigen types in fixed-capacity members (no
// allocation in the time-step loop; fixed-size copies for the common sizes).
template <int N>
class PluginLaw final : public Controller<N> {
 public:
  using D = Dims<N>;
  PluginLaw(const ftclab_controller* c, std::string source, const ControllerParams& p, int n)
      : c_(c), source_(std::move(source)), n_(n), M_(n, n), C_(n, n) {
    for (const std::vector<double>& g : p.gains) gains_.push_back(g.at(0));
    size_ = c_->state_size(n, gains_.data());
    // Every state is integrated, traced and kept per run: 2^30 of them would take gigabytes per run.
    if (size_ < 0 || size_ > kMaxLawStates)
      throw ControllerFailure("controller " + std::string(c_->name) + " (" + source_ + "): state_size returned " +
                               std::to_string(size_) + "; it must be in [0, " + std::to_string(kMaxLawStates) + "]");
  }
  int state_size() const override { return size_; }
  std::vector<std::string> state_names() const override {
    std::vector<std::string> names;
    for (int k = 1; k <= size_; ++k) {  // appended: GCC 12 warns falsely on "literal" + std::string
      names.emplace_back("x");
      names.back() += std::to_string(k);
    }
    return names;
  }
  void initial_state(ControllerState& x) const override {
    x.setZero(size_);
    c_->initial_state(n_, gains_.data(), x.data());
  }
  void compute(const ControlInput<N>& in, const ControllerState& x, typename D::VecN& tau,
               ControllerState& xdot) const override {
    M_ = in.M;  // Eigen's column-major to the ABI's row-major
    C_ = in.C;
    const ftclab_control_input ci{in.t,          n_,        in.qr.data(), in.dqr.data(), in.qd.data(),
                                  in.dqd.data(), in.ddqd.data(), M_.data(), C_.data(),  x.data()};
    tau.resize(n_);
    const int code = c_->compute(&ci, gains_.data(), tau.data(), xdot.data());
    if (code != 0)
      throw ControllerFailure("controller " + std::string(c_->name) + " (" + source_ + ") failed at t = " +
                               number_text(in.t) + " s: compute returned " + std::to_string(code));
  }

 private:
  const ftclab_controller* c_;
  std::string source_;
  int n_, size_ = 0;
  std::vector<double> gains_;
  // Row-major n x n (a 1 x 1 matrix must be column-major in Eigen: the same bytes).
  using RowMajorMat = Eigen::Matrix<double, N, N, N == 1 ? Eigen::ColMajor : Eigen::RowMajor, D::MaxN, D::MaxN>;
  mutable RowMajorMat M_, C_;  // per run: a law object is never shared between threads
};

template <int N>
LawFactory<N> plugin_factory(const ftclab_controller* c, const std::string& source) {
  return [c, source](const ControllerParams& p, int n) -> std::unique_ptr<Controller<N>> {
    return std::make_unique<PluginLaw<N>>(c, source, p, n);
  };
}

// A plugin may declare at most this many gains (each is a JSON key, a CSV
// column of tuning histories, a dimension of a search).
constexpr int kMaxPluginGains = 256;

// state_size with the default gains for every joint count a robot may have:
// a bad size is the plugin's fault, refused at load rather than when a run
// starts (a run still checks it for its own gains and n).
void check_state_sizes(const ftclab_controller& c, const std::string& named, const ControllerDescription& d) {
  std::vector<double> defaults;
  for (const GainDescription& g : d.gains) defaults.push_back(g.default_value);
  for (int n = 1; n <= kMaxLinks; ++n) {
    const int size = c.state_size(n, defaults.data());
    if (size < 0 || size > kMaxLawStates)
      throw SpecError("", named + ": state_size(n = " + std::to_string(n) + ", default gains) returned " +
                              std::to_string(size) + "; it must be in [0, " + std::to_string(kMaxLawStates) + "]");
  }
}

ControllerDescription describe(const ftclab_controller& c, const std::string& path, int index) {
  const std::string who = "plugin " + path + ": controller " + std::to_string(index);
  if (c.abi_version != FTCLAB_CONTROLLER_ABI_VERSION)
    throw SpecError("", who + " has ABI version " + std::to_string(c.abi_version) + ", this ftclab speaks version " +
                            std::to_string(FTCLAB_CONTROLLER_ABI_VERSION));
  if (!c.name || !*c.name) throw SpecError("", who + " has no name");
  const std::string named = "plugin " + path + ": controller \"" + c.name + "\"";
  if (!c.state_size) throw SpecError("", named + " has a null state_size");
  if (!c.initial_state) throw SpecError("", named + " has a null initial_state");
  if (!c.compute) throw SpecError("", named + " has a null compute");
  if (c.gain_count < 0 || c.gain_count > kMaxPluginGains)
    throw SpecError("", named + " has gain_count " + std::to_string(c.gain_count) + "; it must be in [0, " +
                            std::to_string(kMaxPluginGains) + "]");
  if (c.gain_count > 0 && !c.gains)
    throw SpecError("", named + " has gain_count " + std::to_string(c.gain_count) + " and no gains");
  ControllerDescription d;
  d.name = c.name;
  d.description = c.description ? c.description : "";
  d.source = path;
  d.states_from_law = true;
  for (int k = 0; k < c.gain_count; ++k) {
    const ftclab_gain_info& g = c.gains[k];
    if (!g.name || !*g.name) throw SpecError("", named + ": gain " + std::to_string(k) + " has no name");
    const std::string gain = named + ": gain \"" + g.name + "\"";
    if (!std::isfinite(g.default_value))
      throw SpecError("", gain + " has the default " + number_text(g.default_value) + "; it must be finite");
    if (std::isnan(g.low) || std::isnan(g.high))
      throw SpecError("", gain + " has the range [" + number_text(g.low) + ", " + number_text(g.high) +
                              "]; low and high must be numbers (-INFINITY, INFINITY for no bound)");
    d.gains.push_back({g.name, "", GainKind::scalar, g.default_value, {g.low, g.high, false, false}, g.log_scale != 0});
  }
  check_state_sizes(c, named, d);
  d.law = {plugin_factory<1>(&c, path), plugin_factory<2>(&c, path), plugin_factory<3>(&c, path),
           plugin_factory<Eigen::Dynamic>(&c, path)};
  return d;
}

// A path with a slash is that file. A bare name is the file of that name in
// the current folder when there is one (dlopen alone would look for it on
// the library path only), else a library found on the library path
// (LD_LIBRARY_PATH, the cache of ldconfig), as dlopen looks names up.
void* open_plugin_library(const std::string& path) {
  std::error_code ec;
  const bool bare = path.find('/') == std::string::npos;
  if (std::filesystem::is_regular_file(path, ec)) {
    void* lib = dlopen((bare ? "./" + path : path).c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!lib) throw SpecError("", "plugin " + path + ": not a loadable shared library (" + dlerror() + ")");
    return lib;
  }
  if (!bare) throw SpecError("", "plugin " + path + ": no such file");
  void* lib = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!lib)
    throw SpecError("", "plugin " + path + ": no such file in the current folder, and not loadable from the library path (" +
                            dlerror() + ")");
  return lib;
}

}  // namespace

void load_controller_plugins(const std::vector<std::string>& paths) {
  for (const std::string& path : paths) {
    void* lib = open_plugin_library(path);  // kept open: its laws live as long as the process
    using Entry = const ftclab_controller* (*)(int*);
    const auto entry = reinterpret_cast<Entry>(dlsym(lib, "ftclab_controllers"));
    if (!entry) throw SpecError("", "plugin " + path + ": no symbol ftclab_controllers");
    int count = 0;
    const ftclab_controller* controllers = entry(&count);
    if (!controllers || count < 1)
      throw SpecError("", "plugin " + path + ": ftclab_controllers returned " + std::to_string(count) + " controllers");
    std::vector<ControllerDescription> found;
    for (int k = 0; k < count; ++k) found.push_back(describe(controllers[k], path, k));
    // Every controller of the library checked before any registers: a refused library leaves none behind.
    for (const ControllerDescription& d : found) {
      try {
        check_controller_description(d);
      } catch (const std::invalid_argument& e) {
        throw SpecError("", "plugin " + path + ": " + e.what());
      }
    }
    for (ControllerDescription& d : found) {
      try {
        register_controller(std::move(d));
      } catch (const std::invalid_argument& e) {
        throw SpecError("", "plugin " + path + ": " + e.what());
      }
    }
  }
}

}  // namespace ftclab
