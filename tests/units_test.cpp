// Every run metric, every controller estimate and every numeric scenario field
// states its unit (a pure number says "" on purpose: each such name is listed
// here, so a new quantity left without a unit fails), and the schemas and the
// registry document carry it where the service serves them from.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "core/controllers/registry.hpp"
#include "core/sim/registry_document.hpp"
#include "core/montecarlo/campaign_schema.hpp"
#include "core/scenario/field_schema.hpp"
#include "core/scenario/scenario_fields.hpp"
#include "core/scenario/scenario_schema.hpp"
#include "core/sim/metrics.hpp"

namespace ftclab {
namespace {

using nlohmann::json;

// The units the page prints: SI, a space between factors, powers as superscripts.
const std::set<std::string> kUnits = {"rad", "rad/s", "rad/s²", "rad s", "rad s²", "s", "m", "kg", "kg m²",
                                      "N m", "N² m² s", "1/s", "1/s²", "N m/rad", "N m s/rad", "rad or m"};

// Names that are pure numbers: ratios, flags, indices, counts, seeds.
const std::set<std::string> kDimensionlessMetrics = {
    "max_velocity_ratio", "max_velocity_ratio_joint", "max_effort_ratio", "max_effort_ratio_joint", "diverged",
    "success", "b_hat_final", "effectiveness_estimate_final"};
const std::set<std::string> kDimensionlessFields = {
    "/plant/base_mass_scale", "/plant/base_inertia_scale", "/plant/link_mass_scale", "/plant/link_inertia_scale",
    "/faults/*/actuator",     "/faults/*/effectiveness",   "/faults/*/duty",         "/simulation/record_every",
    "/simulation/seed"};

bool numeric(FieldType t) {
  return t == FieldType::number || t == FieldType::integer || t == FieldType::seed || t == FieldType::per_joint ||
         t == FieldType::torque_limit || t == FieldType::joint_positions;
}

void expect_unit(const std::string& name, const std::string& unit, const std::set<std::string>& dimensionless) {
  if (dimensionless.count(name)) EXPECT_EQ(unit, "") << name << " is a pure number";
  else EXPECT_TRUE(kUnits.count(unit)) << name << ": unit \"" << unit << "\" (empty only for a pure number listed above)";
}

TEST(Units, EveryMetricHasOne) {
  const auto& docs = metric_descriptions();
  ASSERT_EQ(docs.size(), metric_names().size());
  for (std::size_t k = 0; k < docs.size(); ++k) {
    EXPECT_EQ(docs[k].name, metric_names()[k]);
    EXPECT_EQ(docs[k].boolean, is_boolean_metric(k)) << docs[k].name;
    EXPECT_FALSE(docs[k].description.empty()) << docs[k].name;
    expect_unit(docs[k].name, docs[k].unit, kDimensionlessMetrics);
  }
  // As docs/model.md defines them.
  const json served = metric_descriptions_json();
  auto unit_of = [&](const char* name) {
    for (const json& m : served)
      if (m["name"] == name) return m["unit"].get<std::string>();
    return std::string("(none)");
  };
  EXPECT_EQ(unit_of("max_error_after_settle"), "rad");
  EXPECT_EQ(unit_of("itae"), "rad s²");
  EXPECT_EQ(unit_of("max_torque"), "N m");
  EXPECT_EQ(unit_of("control_energy"), "N² m² s");
  EXPECT_EQ(unit_of("diverged_at"), "s");
  EXPECT_EQ(unit_of("success"), "");
}

TEST(Units, EveryEstimateHasOneAndTheRegistryDocumentCarriesThem) {
  const json doc = registry_document();
  ASSERT_TRUE(doc.contains("metrics"));
  EXPECT_EQ(doc["metrics"], metric_descriptions_json());
  for (const ControllerDescription* c : registered_controllers()) {
    for (const EstimateDescription& e : c->estimates) expect_unit(e.metric, e.unit, kDimensionlessMetrics);
    for (const GainDescription& g : c->gains)
      if (g.unit && !g.unit->empty()) {
        EXPECT_TRUE(kUnits.count(*g.unit)) << c->name << "." << g.name << ": " << *g.unit;
      }
  }
  const json& aftc = doc["controllers"][0];
  ASSERT_EQ(aftc["name"], "aftc");
  EXPECT_EQ(aftc["estimates"][1]["metric"], "k_hat_final");
  EXPECT_EQ(aftc["estimates"][1]["unit"], "N m");
  EXPECT_EQ(aftc["estimates"][0]["unit"], "");  // b_hat: explicit, not missing
  for (const json& g : aftc["gains"]) {
    ASSERT_TRUE(g.contains("unit")) << g["name"];
    if (g["name"] == "lambda") {
      EXPECT_EQ(g["unit"], "1/s");
    }
    if (g["name"] == "epsilon") {
      EXPECT_TRUE(g["unit"].is_null());  // one gain in two laws of different units
    }
  }
}

// "/robot/links/*/mass" -> "/properties/robot/properties/links/items/properties/mass".
json::json_pointer schema_pointer(const std::string& pattern) {
  std::string out;
  for (std::size_t i = 0; i < pattern.size();) {
    const std::size_t next = pattern.find('/', i + 1);
    const std::string token = pattern.substr(i + 1, (next == std::string::npos ? pattern.size() : next) - i - 1);
    out += token == "*" ? "/items" : "/properties/" + token;
    i = next == std::string::npos ? pattern.size() : next;
  }
  return json::json_pointer(out);
}

TEST(Units, EveryNumericScenarioFieldHasOneInTheSchema) {
  const json schema = scenario_schema();
  int checked = 0;
  for (const FieldDoc& f : scenario_fields().all()) {
    if (!numeric(f.type)) {
      EXPECT_EQ(f.unit, "") << f.pointer << " holds no number";
      continue;
    }
    expect_unit(f.pointer, f.unit, kDimensionlessFields);
    const json::json_pointer p = schema_pointer(f.pointer);
    ASSERT_TRUE(schema.contains(p)) << f.pointer;
    ASSERT_TRUE(schema[p].contains(kUnitKeyword)) << f.pointer << ": an empty unit is stated, not left out";
    EXPECT_EQ(schema[p][kUnitKeyword], f.unit) << f.pointer;
    ++checked;
  }
  EXPECT_GE(checked, 35);
  EXPECT_EQ(schema["properties"]["plant"]["properties"]["link_mass_scale"][kUnitKeyword], "");
  EXPECT_EQ(schema["properties"]["faults"]["items"]["properties"]["start"][kUnitKeyword], "s");
  EXPECT_EQ(schema["properties"]["disturbance"]["properties"]["amplitude"][kUnitKeyword], "N m");
}

TEST(Units, GainsCarryTheirsWhereTheLawFixesOne) {
  const json gains = controller_gains_schema(controller_description("ctc"));
  EXPECT_EQ(gains["properties"]["kp"][kUnitKeyword], "1/s²");
  EXPECT_EQ(gains["properties"]["kv"][kUnitKeyword], "1/s");
  const json ntsmc = controller_gains_schema(controller_description("ntsmc"));
  EXPECT_FALSE(ntsmc["properties"]["alpha"].contains(kUnitKeyword));  // rad^(a-1): follows the exponent a
  EXPECT_EQ(ntsmc["properties"]["a"][kUnitKeyword], "");
}

TEST(Units, TheCampaignSchemaEmbedsTheScenarioWithUnitsAndAddsNoneOfItsOwn) {
  const json schema = campaign_schema();
  EXPECT_EQ(schema["$defs"]["scenario"]["properties"]["robot"]["properties"]["base"]["properties"]["mass"][kUnitKeyword],
            "kg");
  // A dispersion's bounds are in the unit of the field at its path, which the schema cannot name.
  EXPECT_FALSE(schema["properties"]["dispersions"]["items"]["properties"]["low"].contains(kUnitKeyword));
}

}  // namespace
}  // namespace ftclab
