// The report writer (server/report.hpp) on its own: the data element filled
// with JSON that no string can break out of, the template's refusal without
// it, and the replays a report holds for a simulate job and a campaign, each
// within the row bound and equal to the trace route's own replay.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "core/util/json_text.hpp"
#include "server/report.hpp"

namespace ftclab::server {
namespace {

using nlohmann::json;

const std::string kSlot = "<script id=\"ftclab-report-data\" type=\"application/json\">null</script>";
const std::string kTemplate = "<html><body><main></main>" + kSlot + "<script>run()</script></body></html>";

// The data element's text of a filled report.
std::string data_text(const std::string& html) {
  const std::string open = "<script id=\"ftclab-report-data\" type=\"application/json\">";
  const std::size_t at = html.find(open) + open.size();
  return html.substr(at, html.find("</script>", at) - at);
}

TEST(ReportWriter, NoStringEndsTheDataElement) {
  const std::string hostile = "</script><script>alert(1)</script><!-- & \xe2\x80\xa8";
  ReportInputs in;
  in.job = {{"id", 7}, {"kind", "montecarlo"}, {"name", hostile}, {"spec", {{"note", hostile}}}};
  in.result = {{"note", hostile}};
  in.samples_csv = "sample,controller\n0,</script>\n";
  const std::string html = report_html(kTemplate, in);
  const std::string data = data_text(html);
  EXPECT_EQ(data.find('<'), std::string::npos);
  EXPECT_EQ(data.find('>'), std::string::npos);
  EXPECT_EQ(data.find('&'), std::string::npos);
  // The template around it is intact, and the JSON reads back to the same strings.
  EXPECT_NE(html.find("<script>run()</script></body></html>"), std::string::npos);
  const json back = json::parse(data);
  EXPECT_EQ(back["job"]["name"], hostile);
  EXPECT_EQ(back["job"]["spec"]["note"], hostile);
  EXPECT_EQ(back["result"]["note"], hostile);
  EXPECT_EQ(back["samples_csv"], *in.samples_csv);
  EXPECT_FALSE(back.contains("history_csv"));  // left out, not null
  EXPECT_TRUE(back["controllers"]["controllers"].is_array());
  EXPECT_TRUE(back["generated"]["by"].get<std::string>().starts_with("ftclab "));
}

TEST(ReportWriter, ATemplateWithoutTheDataElementIsRefused) {
  EXPECT_THROW(report_html("<html><body>no slot</body></html>", ReportInputs{}), std::runtime_error);
  EXPECT_EQ(script_json(json("a<b>&c")), "\"a\\u003cb\\u003e\\u0026c\"");
}

TEST(ReportWriter, ACsvOverTheBoundIsLeftOutAndSaidSo) {
  ReportInputs in;
  std::optional<std::string> slot;
  add_report_csv(in, slot, "samples.csv", std::string(kReportMaxCsvBytes + 1, 'x'));
  EXPECT_FALSE(slot);
  EXPECT_TRUE(in.omitted.contains("samples.csv"));
  add_report_csv(in, slot, "history.csv", "evaluation\n1\n");
  EXPECT_EQ(slot, "evaluation\n1\n");
}

// The paper scenario, 20 s at dt 1 ms: 20,000 steps, more rows than a report's trace holds.
json paper_scenario() {
  return {{"simulation", {{"duration", 20.0}, {"dt", 0.001}, {"record_every", 1}}},
          {"faults", json::array({{{"actuator", 0}, {"start", 5.0}, {"effectiveness", 0.7}}})}};
}

TEST(ReportWriter, ASimulateJobHoldsItsRunWithinTheRowBound) {
  JobRecord job;
  job.kind = JobKind::simulate;
  job.spec = json_text(paper_scenario());
  ReportInputs in;
  ReplayCache cache;
  add_report_traces(in, job, Limits{}, cache);
  ASSERT_TRUE(in.traces.contains("0|")) << in.omitted.dump();
  const json& t = in.traces["0|"];
  EXPECT_LE(static_cast<long long>(t["data"]["t"].size()), kReportTraceRows);
  EXPECT_GT(t["data"]["t"].size(), kReportTraceRows / 2);
  // The metrics do not depend on the rows recorded: the same as the trace route's full replay.
  const json full = replay_trace(job, 0, "", 0, Limits{}, cache);
  EXPECT_EQ(t["metrics"], full["metrics"]);
}

TEST(ReportWriter, ACampaignHoldsItsFirstWorstSamplesPerController) {
  JobRecord job;
  job.kind = JobKind::montecarlo;
  job.spec = json_text({{"scenario", paper_scenario()},
                        {"controllers", {"aftc", "ctc"}},
                        {"samples", 6},
                        {"dispersions", json::array({{{"path", "/faults/0/effectiveness"}, {"distribution", "uniform"}, {"low", 0.2}, {"high", 1.0}}})}});
  ReportInputs in;
  // The summary's worst lists, as ftclab mc writes them (only the samples matter here).
  in.result = {{"controllers",
                {{"aftc", {{"worst", json::array({{{"sample", 4}}, {{"sample", 1}}, {{"sample", 2}}, {{"sample", 5}}})}}},
                 {"ctc", {{"worst", json::array({{{"sample", 0}}})}}}}}};
  ReplayCache cache;
  add_report_traces(in, job, Limits{}, cache);
  EXPECT_EQ(in.traces.size(), 4u) << in.omitted.dump();
  for (const char* key : {"4|aftc", "1|aftc", "2|aftc", "0|ctc"}) EXPECT_TRUE(in.traces.contains(key)) << key;
  EXPECT_FALSE(in.traces.contains("5|aftc"));  // the fourth worst: replayed by the service, not held
  EXPECT_EQ(in.traces["4|aftc"]["sample"], 4);
  EXPECT_EQ(in.traces["4|aftc"]["controller"], "aftc");
  EXPECT_EQ(in.traces["4|aftc"]["values"], replay_trace(job, 4, "aftc", 0, Limits{}, cache)["values"]);
}

TEST(ReportWriter, AReplayThatFailsIsLeftOutAndTheRestStands) {
  JobRecord job;
  job.kind = JobKind::montecarlo;
  job.spec = json_text({{"scenario", paper_scenario()}, {"controllers", {"aftc"}}, {"samples", 3}});
  ReportInputs in;
  in.result = {{"controllers", {{"aftc", {{"worst", json::array({{{"sample", 99}}, {{"sample", 1}}})}}}}}};
  ReplayCache cache;
  add_report_traces(in, job, Limits{}, cache);
  EXPECT_TRUE(in.traces.contains("1|aftc"));
  EXPECT_TRUE(in.omitted.contains("sample 99|aftc"));
}

}  // namespace
}  // namespace ftclab::server
