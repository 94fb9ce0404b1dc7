#include "campaign/campaign.h"

#include <filesystem>
#include <set>

#include "core/config.h"

namespace heli::campaign {

namespace fs = std::filesystem;

std::vector<std::string> CampaignFile::Validate() const {
  config::Problems p;
  p.Require(scenario.empty() != scenarios.empty(), "scenario|scenarios",
            "give exactly one of the two: a scenario file, or a list of them");
  std::set<std::string> names;
  for (size_t i = 0; i < scenarios.size(); ++i) {
    const std::string stem = fs::path(scenarios[i]).stem().string();
    p.Require(names.insert(stem).second, "scenarios." + std::to_string(i), "'" + stem + "' is named twice");
  }
  p.Require(runs >= 1 && runs <= 1'000'000, "runs", "must be in 1..1000000");
  std::set<std::string> keys;
  for (size_t i = 0; i < dispersions.size(); ++i) {
    const std::string at = "dispersions." + std::to_string(i);
    p.Nest(at, dispersions[i].Validate());
    p.Require(keys.insert(dispersions[i].key).second, at + ".key", "'" + dispersions[i].key + "' is dispersed twice");
  }
  for (size_t i = 0; i < sets.size(); ++i) {
    p.Require(sets[i].find('=') != std::string::npos, "sets." + std::to_string(i), "expected path=value");
  }
  return p.Take();
}

CampaignFile LoadCampaignFile(const std::string& path) {
  CampaignFile file;
  config::Load(config::Document::Load(path), file);
  // Absolute: the same campaign wherever it is started from (a Slurm task, a resume elsewhere).
  const auto absolute = [&](const fs::path& scenario) {
    return fs::absolute(scenario.is_relative() ? fs::path(path).parent_path() / scenario : scenario)
        .lexically_normal()
        .string();
  };
  // A scenario that is not there is named by the key that names it.
  std::vector<std::string> problems;
  const auto resolve = [&](std::string& scenario, const std::string& key) {
    const std::string given = scenario;
    scenario = absolute(scenario);
    std::error_code ec;
    if (!fs::is_regular_file(scenario, ec)) {
      problems.push_back(key + ": '" + given + "' (" + scenario + "): file not found (expected a scenario file)");
    }
  };
  for (size_t i = 0; i < file.scenarios.size(); ++i) resolve(file.scenarios[i], "scenarios." + std::to_string(i));
  if (!file.scenario.empty()) resolve(file.scenario, "scenario");
  config::ThrowIfAny(path, problems);
  return file;
}

std::vector<PlannedRun> PlanRuns(const CampaignFile& file, const std::vector<std::string>& extra_sets) {
  const std::vector<std::string> scenarios = file.scenarios.empty() ? std::vector{file.scenario} : file.scenarios;
  std::vector<PlannedRun> plan;
  for (const std::string& scenario : scenarios) {
    for (long i = 0; i < file.runs; ++i) {
      PlannedRun r;
      r.index = static_cast<long>(plan.size());
      r.scenario = scenario;
      r.seed = RunSeed(file.seed, i);
      r.drawn = DrawRun(file.dispersions, file.seed, i);
      r.sets = file.sets;
      r.sets.insert(r.sets.end(), extra_sets.begin(), extra_sets.end());
      for (const DrawnValue& d : r.drawn) r.sets.push_back(d.Override());
      if (scenarios.size() > 1) r.drawn.insert(r.drawn.begin(), {"scenario", fs::path(scenario).stem().string()});
      plan.push_back(std::move(r));
    }
  }
  return plan;
}

int CampaignCommand(const CampaignOptions& o, const std::string& self, ValidateFn validate) {
  CampaignFile file = LoadCampaignFile(o.file);
  if (o.runs) file.runs = *o.runs;
  config::ThrowIfAny(o.file + " (with --runs)", file.Validate());
  BatchOptions batch = o.batch;
  batch.origin = o.file;
  if (batch.out.empty()) batch.out = (fs::path("runs") / fs::path(o.file).stem()).string();
  return RunBatch(PlanRuns(file, o.sets), batch, self, validate);
}

}  // namespace heli::campaign
