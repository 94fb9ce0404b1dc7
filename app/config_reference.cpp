#include "app/config_reference.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <vector>

#include "campaign/campaign.h"
#include "core/config.h"
#include "core/config_describe.h"
#include "hil/run_config.h"
#include "world/sea_state.h"

namespace heli::app {
namespace {

namespace fs = std::filesystem;
using config::KeyDescription;

std::string Trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One table of the reference: the keys under `root` ("" for the whole struct), shown without it.
struct Section {
  std::string title;
  std::string intro;
  std::string root;
  std::vector<KeyDescription> keys;
};

// The keys of a run's configuration, probed against its own Validate. The scene's keys depend
// on its ground style (only the style's own section is a key): every style is described, each
// key once.
std::vector<KeyDescription> RunKeys(hil::RunConfig config) {
  std::vector<KeyDescription> keys;
  std::set<std::string> seen;
  for (const char* style : {"grass", "airfield", "sea", "urban", "image"}) {
    hil::RunConfig styled = config;
    styled.scene_params.ground.style = style;
    for (KeyDescription& k : config::Describer::Describe(styled, [&] { return styled.Validate(); })) {
      if (k.path == "scene_params.ground.style") k.value = "grass";
      if (seen.insert(k.path).second) keys.push_back(std::move(k));
    }
  }
  return keys;
}

std::string Cell(std::string s) {
  std::string out;
  for (const char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

std::string Code(const std::string& s) { return s.empty() ? "" : "`" + Cell(s) + "`"; }

// The comment path of a key: list items as "key[]" (as YamlKeyComments names them).
std::string Table(const Section& section, const std::map<std::string, std::string>& comments) {
  std::string md = "## " + section.title + "\n\n" + section.intro + "\n\n";
  md += "| key | type | default | unit | accepted (what Validate says otherwise) | meaning |\n";
  md += "| --- | --- | --- | --- | --- | --- |\n";
  for (const KeyDescription& k : section.keys) {
    const std::string shown = section.root.empty() ? k.path : k.path.substr(section.root.size() + 1);
    std::string accepted;
    for (const std::string& a : k.accepted) accepted.append(accepted.empty() ? "" : "; ").append(a);
    if (accepted.empty() && k.type != "flag" && k.type != "map" && k.type != "list of maps") accepted = "any";
    const auto comment = comments.find(k.path);
    const std::string leaf = k.path.substr(k.path.rfind('.') + 1);
    md += "| " + Code(shown) + " | " + k.type + (k.optional ? ", optional" : "") + " | " + Code(k.value) + " | " +
          UnitOfKey(leaf) + " | " + Cell(accepted) + " | " + Cell(comment == comments.end() ? "" : comment->second) +
          " |\n";
  }
  return md + "\n";
}

}  // namespace

std::map<std::string, std::string> YamlKeyComments(const std::string& text, const std::string& prefix) {
  struct Level {
    std::size_t indent;
    std::string path;
  };
  std::map<std::string, std::string> out;
  std::vector<Level> stack;
  std::vector<std::string> above;    // comment lines right above the next key
  std::string last_key;              // the last key with a comment on its line ...
  std::size_t last_comment_col = 0;  // ... and where that comment starts
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos || Trimmed(line).empty()) {
      above.clear();
      last_key.clear();
      continue;
    }
    if (line[indent] == '#') {
      const std::string comment = Trimmed(line.substr(indent + 1));
      if (!last_key.empty() && indent == last_comment_col) {
        out[last_key] += " " + comment;  // lined up under the comment beside a key: its continuation
      } else {
        above.push_back(comment);
        last_key.clear();
      }
      continue;
    }
    const bool item = line.compare(indent, 2, "- ") == 0;
    const std::size_t key_at = item ? line.find_first_not_of(' ', indent + 2) : indent;
    std::size_t key_end = key_at;
    while (key_end < line.size() && (std::isalnum(static_cast<unsigned char>(line[key_end])) || line[key_end] == '_')) {
      ++key_end;
    }
    if (key_end == key_at || key_end >= line.size() || line[key_end] != ':') {
      above.clear();  // a list's scalar item or a continued value: no key
      last_key.clear();
      continue;
    }
    while (!stack.empty() && stack.back().indent >= indent) stack.pop_back();
    if (item) {
      stack.push_back({indent, (stack.empty() ? prefix.substr(0, prefix.size() ? prefix.size() - 1 : 0) : stack.back().path) + "[]"});
    }
    const std::string parent = stack.empty() ? prefix : stack.back().path + ".";
    const std::string path = parent + line.substr(key_at, key_end - key_at);
    stack.push_back({key_at, path});
    const std::string rest = line.substr(key_end + 1);
    const std::size_t hash = rest.find(" #");
    std::string comment;
    if (hash != std::string::npos) {
      comment = Trimmed(rest.substr(hash + 2));
      last_key = path;
      last_comment_col = key_end + 1 + hash + 1;
    } else {
      last_key.clear();
      for (const std::string& a : above) comment.append(comment.empty() ? "" : " ").append(a);
    }
    if (!comment.empty() && !out.count(path)) out[path] = comment;
    above.clear();
  }
  return out;
}

std::string UnitOfKey(const std::string& key) {
  // Longest suffix first: "_deg_s" before "_s", "_mps2" before "_mps".
  static const std::vector<std::pair<std::string, std::string>> kUnits = {
      {"_m_per_min", "m/min"}, {"_rad_s", "rad/s"}, {"_deg_s", "deg/s"}, {"_per_s", "1/s"}, {"_mps2", "m/s²"},
      {"_mps", "m/s"},         {"_dps", "deg/s"},   {"_deg", "deg"},     {"_rad", "rad"},   {"_m2", "m²"},
      {"_ms", "ms"},           {"_us", "µs"},       {"_kt", "kt"},       {"_px", "px"},     {"_hz", "Hz"},
      {"_kw", "kW"},           {"_kg", "kg"},       {"_percent", "%"},   {"_dn", "gray levels"},
      {"_s", "s"},             {"_m", "m"}};
  for (const auto& [suffix, unit] : kUnits) {
    if (key.size() > suffix.size() && key.compare(key.size() - suffix.size(), suffix.size(), suffix) == 0) return unit;
  }
  return "";
}

std::string ConfigReferenceMarkdown(const std::string& data_dir) {
  const fs::path data(data_dir);
  // The defaults a scenario starts from: every parameter file, no scenario key set.
  const hil::RunConfig defaults = hil::LoadRunConfig(config::Document::Parse("{}", "the defaults"), data.string(), {});
  std::vector<Section> sections = {
      {"Scenario files", "`scenarios/*.yaml`, and `--set PATH=VALUE` on any `heli-hil` command that runs one. The "
                         "defaults are `hil/defaults.yaml`'s; the sections below are keys of a scenario too, under "
                         "`plant`, `camera`, `vision`, `control` and `scene_params`.",
       "", {}},
      {"Plant (`sim/bo105.yaml`)", "A scenario's `plant:`; `--set plant.PATH=VALUE`.", "plant", {}},
      {"Camera (`scenes/camera.yaml`)", "A scenario's `camera:`; `--set camera.PATH=VALUE`.", "camera", {}},
      {"Vision sensor (`vision/vision.yaml`)", "A scenario's `vision:`; `--set vision.PATH=VALUE`.", "vision", {}},
      {"Controller (`control/control.yaml`)", "A scenario's `control:`; `--set control.PATH=VALUE`.", "control", {}},
      {"Scene files (`scenes/*.yaml`)",
       "The file a scenario's `scene:` names (its keys at the top level), or inline under a scenario's `scene_params:`. "
       "Only the ground style's own section (`ground.airfield`, `ground.sea`, ...) is a key.",
       "scene_params", {}}};
  for (KeyDescription& k : RunKeys(defaults)) {
    Section* home = &sections.front();
    for (Section& s : sections) {
      if (!s.root.empty() && k.path.rfind(s.root + ".", 0) == 0) home = &s;
    }
    home->keys.push_back(std::move(k));
  }
  campaign::CampaignFile campaign;
  Section campaign_section{"Campaign files (`campaigns/*.yaml`)",
                           "`heli-hil campaign FILE`: a scenario flown many times with its parameters dispersed.",
                           "", config::Describer::Describe(campaign, [&] { return campaign.Validate(); })};

  world::SeaStateTable sea = world::LoadSeaStateTable((data / "world/sea.yaml").string());
  world::BoatTable boats = world::LoadBoatTable((data / "world/boats.yaml").string());
  Section sea_section{"The sea (`world/sea.yaml`)",
                      "The wave spectrum's shape and summation, and the sea states by name (`heli-hil sea-motion`).", "",
                      config::Describer::Describe(sea, [&] { return sea.Validate(); })};
  Section boats_section{"Boats (`world/boats.yaml`)",
                        "Each boat's seakeeping (world/boat_motion.h), and the deck limits it is judged by.", "",
                        config::Describer::Describe(boats, [&] { return boats.Validate(); })};

  // The comments beside the keys in the files that set them (the first file that comments a key).
  std::map<std::string, std::string> comments, campaign_comments, sea_comments, boats_comments;
  const auto add = [](std::map<std::string, std::string>& into, const std::map<std::string, std::string>& from) {
    for (const auto& [path, text] : from) into.emplace(path, text);
  };
  add(comments, YamlKeyComments(ReadText(data / "hil/defaults.yaml")));
  add(comments, YamlKeyComments(ReadText(data / "sim/bo105.yaml"), "plant."));
  add(comments, YamlKeyComments(ReadText(data / "scenes/camera.yaml"), "camera."));
  add(comments, YamlKeyComments(ReadText(data / "vision/vision.yaml"), "vision."));
  add(comments, YamlKeyComments(ReadText(data / "control/control.yaml"), "control."));
  std::vector<fs::path> scenes, campaigns;
  for (const auto& e : fs::directory_iterator(data / "scenes")) {
    if (e.path().extension() == ".yaml" && e.path().filename() != "camera.yaml") scenes.push_back(e.path());
  }
  for (const auto& e : fs::directory_iterator(data / "campaigns")) {
    if (e.path().extension() == ".yaml") campaigns.push_back(e.path());
  }
  std::sort(scenes.begin(), scenes.end());
  std::sort(campaigns.begin(), campaigns.end());
  for (const fs::path& p : scenes) add(comments, YamlKeyComments(ReadText(p), "scene_params."));
  for (const fs::path& p : campaigns) add(campaign_comments, YamlKeyComments(ReadText(p)));
  add(sea_comments, YamlKeyComments(ReadText(data / "world/sea.yaml")));
  add(boats_comments, YamlKeyComments(ReadText(data / "world/boats.yaml")));

  std::string md =
      "# Configuration reference\n\n"
      "Every key of every configuration file, generated by `heli-hil config-reference` from the parameters' own\n"
      "declarations: the key and its type from its struct, the default from the parameter files, what it accepts\n"
      "from its validation (each key set to values nothing should take, and what the check says of it), the unit\n"
      "from its name's suffix (no suffix: SI), the meaning from the comment beside it in the file that sets it.\n"
      "Do not edit it: `build/release/heli-hil config-reference > docs/configuration.md` writes it, and a test\n"
      "(`docs.configuration_reference`) fails when it is not current. An unknown key, or a value outside what a\n"
      "key accepts, is refused with the file and the key's path (exit code 2). A list's item is `key[]`: in a\n"
      "file each item is a map; on the command line, `--set key.N.field=V` reaches item N. A key its file does\n"
      "not comment is explained on its page of the guide: [scenarios](scenarios.md), [faults](faults.md),\n"
      "[scenes](scenes.md), [campaigns](campaigns.md), [the plant](plant.md), [integrity](integrity.md).\n\n";
  for (const Section& s : sections) md += Table(s, comments);
  md += Table(campaign_section, campaign_comments);
  md += Table(sea_section, sea_comments);
  md += Table(boats_section, boats_comments);
  return md;
}

int ConfigReferenceCommand() {
  std::fputs(ConfigReferenceMarkdown(hil::DataDir()).c_str(), stdout);
  return 0;
}

}  // namespace heli::app
