// ftclab merge DIR_0 ... DIR_N-1 --out DIR: the shards written by
// `ftclab mc SPEC --shard i/N` become the outputs of one run of SPEC.
#include <iostream>

#include "cli/commands.hpp"
#include "core/distributed/shard_files.hpp"
#include "core/montecarlo/results.hpp"

namespace ftclab::cli {

Action add_merge_command(CLI::App& app) {
  struct MergeArgs {
    std::vector<std::string> shards;
    std::string out = "ftclab-mc";
  };
  auto args = std::make_shared<MergeArgs>();
  CLI::App* sub = app.add_subcommand("merge", "Merge the shard folders of a campaign (ftclab mc --shard) into one result");
  sub->add_option("shards", args->shards, "The shard folders, one per shard, any order")->required();
  sub->add_option("--out", args->out, "Output folder for samples.csv and summary.json")->capture_default_str();
  return [args] {
    const CampaignResult result = merge_shards(args->shards);
    const nlohmann::json summary = write_campaign_outputs(args->out, result);
    std::cout << summary_table(summary) << "\n"
              << "merged " << args->shards.size() << " shards: " << result.brief() << "\n"
              << "wrote " << args->out << "/samples.csv and " << args->out << "/summary.json\n";
    return kExitOk;
  };
}

}  // namespace ftclab::cli
