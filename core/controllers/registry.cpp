#include "core/controllers/registry.hpp"

#include <algorithm>
#include <cctype>
#include <deque>
#include <stdexcept>

#include "core/controllers/built_in_laws.hpp"
#include "core/util/error.hpp"
#include "core/util/json_reader.hpp"
#include "core/util/number_text.hpp"

namespace ftclab {

// Each built-in law's description, defined in its own file (built_in_laws.hpp).
#define FTCLAB_DECLARE_LAW(name, Law) ControllerDescription name##_controller();
FTCLAB_BUILT_IN_LAWS(FTCLAB_DECLARE_LAW)
#undef FTCLAB_DECLARE_LAW

namespace {

// Controller and gain names appear in JSON Pointers, CSV headers and file
// names (compare's history-<controller>.csv): identifiers only.
constexpr const char* kIdentifierRule = "(a letter or '_', then letters, digits or '_', at most 64)";
bool is_identifier(const std::string& s) {
  if (s.empty() || s.size() > 64 || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; });
}

// Descriptions live in a deque so that pointers to them stay valid as plugins register.
struct Registry {
  std::deque<ControllerDescription> storage;
  std::vector<const ControllerDescription*> all;

  Registry() {
#define FTCLAB_ADD_LAW(name, Law) add(name##_controller());
    FTCLAB_BUILT_IN_LAWS(FTCLAB_ADD_LAW)
#undef FTCLAB_ADD_LAW
  }

  void add(ControllerDescription d) {
    check_controller_description(d);
    for (const ControllerDescription* c : all)
      if (c->name == d.name)
        throw std::invalid_argument("controller name \"" + d.name + "\" is already registered (" + c->source + ")");
    storage.push_back(std::move(d));
    all.push_back(&storage.back());
  }
};

}  // namespace

void check_controller_description(const ControllerDescription& d) {
  if (!is_identifier(d.name))
    throw std::invalid_argument("controller name \"" + d.name + "\" is not an identifier " + kIdentifierRule);
  for (const GainDescription& g : d.gains) {
    if (!is_identifier(g.name))
      throw std::invalid_argument("controller \"" + d.name + "\": gain name \"" + g.name + "\" is not an identifier " +
                                  kIdentifierRule);
    if (!(g.range.low <= g.range.high))
      throw std::invalid_argument("controller \"" + d.name + "\": gain \"" + g.name + "\" has low " +
                                  number_text(g.range.low) + " > high " + number_text(g.range.high));
    if (!g.range.contains(g.default_value))
      throw std::invalid_argument("controller \"" + d.name + "\": gain \"" + g.name + "\" default " +
                                  number_text(g.default_value) + " is outside its range (" + g.range.requirement() + ")");
    if (std::count_if(d.gains.begin(), d.gains.end(), [&](const GainDescription& o) { return o.name == g.name; }) > 1)
      throw std::invalid_argument("controller \"" + d.name + "\": gain \"" + g.name + "\" is listed twice");
  }
}

namespace {

std::vector<std::vector<double>> default_gains(const ControllerDescription& type, int n) {
  std::vector<std::vector<double>> gains;
  for (const GainDescription& g : type.gains)
    gains.emplace_back(g.kind == GainKind::scalar ? 1 : static_cast<std::size_t>(n), g.default_value);
  return gains;
}

Registry& registry() {
  static Registry r;
  return r;
}

}  // namespace

const GainDescription* ControllerDescription::find_gain(std::string_view gain) const {
  for (const GainDescription& g : gains)
    if (g.name == gain) return &g;
  return nullptr;
}

std::size_t ControllerDescription::gain_index(std::string_view gain) const {
  for (std::size_t k = 0; k < gains.size(); ++k)
    if (gains[k].name == gain) return k;
  throw std::invalid_argument("controller " + name + " has no gain '" + std::string(gain) + "'");
}

std::vector<std::string> ControllerDescription::state_names(int n) const {
  std::vector<std::string> names;
  for (const StateDescription& s : states) {
    if (s.kind == GainKind::scalar) {
      names.push_back(s.name);
    } else {
      for (int i = 1; i <= n; ++i) {
        names.push_back(s.name);
        names.back() += std::to_string(i);
      }
    }
  }
  return names;
}

const std::vector<const ControllerDescription*>& registered_controllers() { return registry().all; }

const ControllerDescription* find_controller(std::string_view name) {
  for (const ControllerDescription* c : registry().all)
    if (c->name == name) return c;
  return nullptr;
}

const ControllerDescription& controller_description(std::string_view name) {
  if (const ControllerDescription* c = find_controller(name)) return *c;
  throw std::invalid_argument("unknown controller '" + std::string(name) + "'; the controllers are " +
                              controller_names_text());
}

namespace {
std::vector<std::string> controller_names() {
  std::vector<std::string> names;
  for (const ControllerDescription* c : registry().all) names.push_back(c->name);
  return names;
}
}  // namespace

std::string controller_names_text() { return spec::quoted_list(controller_names()); }

const ControllerDescription& controller_named(const nlohmann::json& v, const std::string& path) {
  return *registry().all.at(spec::one_of(v, path, controller_names()));
}

const ControllerDescription& default_controller() { return *registry().all.front(); }

void register_controller(ControllerDescription description) { registry().add(std::move(description)); }

ControllerParams default_controller_params(const ControllerDescription& type, int n) {
  ControllerParams p;
  p.type = type.name;
  p.gains = default_gains(type, n);
  return p;
}

ControllerParams default_controller_params(std::string_view type, int n) {
  return default_controller_params(controller_description(type), n);
}

// ControllerParams is declared with the scenario; its defaults come from here.
ControllerParams::ControllerParams() : type(default_controller().name), gains(default_gains(default_controller(), 2)) {}

const std::vector<double>& ControllerParams::gain(std::string_view name) const {
  return gains.at(controller_description(type).gain_index(name));
}

std::vector<double>& ControllerParams::gain(std::string_view name) {
  return gains.at(controller_description(type).gain_index(name));
}

void ControllerParams::set_gain(std::string_view name, double value) {
  std::vector<double>& v = gain(name);
  std::fill(v.begin(), v.end(), value);
}

}  // namespace ftclab
