// heli-fuzz: a seeded, bounded mutation fuzzer of the loaders of every file a user writes or
// edits: scenarios, scenes, campaigns and the parameter files. Its corpus is the repository's
// own files and the bad-input cases (tests/bad_input/); each input is one of them mutated (bytes
// flipped, spans deleted, YAML tokens and hostile values put in, lines duplicated, swapped,
// re-indented), written in place in a copy of the data folder, and loaded as `heli-hil run` and
// `heli-hil campaign` load it. An input passes when it is accepted (and its resolved
// configuration loads again, as a run's config.yaml must) or rejected with a ConfigError, each
// of whose problems names a file and then a key path or a line (exit code 2 in heli-hil).
// Anything else fails: another exception (heli-hil's exit 4), a crash, or an input that takes
// longer than --hang-s (a watchdog ends the program, naming it). Input i is drawn from its own
// stream of --seed, so `--first i --inputs 1` replays it alone; failing inputs are kept in
// WORK/failures/.
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstring>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "campaign/campaign.h"
#include "core/config.h"
#include "core/rng.h"
#include "hil/metrics.h"
#include "hil/run_config.h"

namespace {

namespace fs = std::filesystem;
using heli::Rng;

enum class Kind { kScenario, kScene, kParameters, kCampaign };

struct CorpusFile {
  fs::path path;  ///< in the work copy of the data folder
  Kind kind;
  std::string text;  ///< its original content
};

std::string ReadFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void WriteFile(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
}

// The data folder's files a user edits, copied into `work`, with the bad-input cases.
std::vector<CorpusFile> MakeCorpus(const fs::path& data, const fs::path& source, const fs::path& work) {
  fs::remove_all(work);
  for (const char* folder : {"hil", "world", "sim", "vision", "control", "scenes", "scenarios", "campaigns"}) {
    fs::create_directories(work / folder);
    fs::copy(data / folder, work / folder, fs::copy_options::recursive);
  }
  fs::create_directories(work / "tests");
  fs::copy(source / "tests" / "bad_input", work / "tests" / "bad_input", fs::copy_options::recursive);
  std::vector<CorpusFile> corpus;
  for (const auto& entry : fs::recursive_directory_iterator(work)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".yaml") continue;
    const std::string relative = fs::relative(entry.path(), work).string();
    Kind kind = Kind::kScenario;
    if (relative.rfind("campaigns/", 0) == 0) kind = Kind::kCampaign;
    else if (relative.rfind("scenes/", 0) == 0 && relative != "scenes/camera.yaml") kind = Kind::kScene;
    else if (relative.rfind("scenarios/", 0) != 0 && relative.rfind("tests/bad_input/", 0) != 0) kind = Kind::kParameters;
    if (relative.rfind("tests/bad_input/scenes/", 0) == 0) kind = Kind::kScene;
    corpus.push_back({entry.path(), kind, ReadFile(entry.path())});
  }
  return corpus;
}

// What YAML and the loaders find hardest: structure, anchors and tags, numbers at and beyond
// every limit, types where others are expected, paths that are no files.
const std::vector<std::string> kTokens = {
    ":", ": ", "-", "- ", "[", "]", "{", "}", ",", "\n", "\n  ", "  ", "\t", "#", "'", "\"", "&a ", "*a", "!!str ",
    "!!binary ", "<<: *a", "? ", "|", ">", "~", "null", "---\n", "...\n", "%YAML 1.2\n", "\\", "\xc3\xa9", "\xff"};
const std::vector<std::string> kValues = {
    "0", "-0", "1", "-1", "2", "0.5", "-0.5", "1e-300", "1e308", "-1e308", "1e309", ".nan", ".inf", "-.inf", "nan",
    "2147483647", "2147483648", "-2147483649", "4294967296", "9223372036854775807", "18446744073709551616",
    "0x7f", "0o17", "1_000", "true", "false", "yes", "no", "~", "null", "\"\"", "''", "[]", "{}", "[1, 2, 3]",
    "{a: 1}", "[[1, 2], [3, 4]]", "[.nan, .inf]", "x", "grass", "image", "sea", "extended", "lockstep",
    "/dev/zero", "/dev/null", "/", ".", "..", "/proc/self/mem", "../../../../etc/passwd", "no_such_file.yaml",
    "no_such_image.png", "scenes/images/test_pattern.png", "../scenes/grass.yaml", "*a", "&a 1"};

size_t Below(Rng& rng, size_t n) { return n == 0 ? 0 : static_cast<size_t>(rng.Uniform() * static_cast<double>(n)); }

template <class T>
const T& Pick(Rng& rng, const std::vector<T>& from) { return from[Below(rng, from.size())]; }

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& l : lines) text += l + "\n";
  return text;
}

// The value of a random `key: value` line replaced (what a user's typo or a script's bug does).
std::string ReplaceValue(Rng& rng, const std::string& text) {
  std::vector<std::string> lines = Lines(text);
  std::vector<size_t> with_value;
  for (size_t i = 0; i < lines.size(); ++i) {
    const size_t colon = lines[i].find(": ");
    if (colon != std::string::npos && lines[i].find('#') > colon) with_value.push_back(i);
  }
  if (with_value.empty()) return text;
  std::string& line = lines[Pick(rng, with_value)];
  line = line.substr(0, line.find(": ") + 2) + Pick(rng, kValues);
  return Joined(lines);
}

std::string MutateOnce(Rng& rng, std::string text) {
  const size_t at = Below(rng, text.size() + 1);
  switch (Below(rng, 10)) {
    case 0:  // a byte flipped
      if (!text.empty()) text[Below(rng, text.size())] = static_cast<char>(rng.Bits() & 0xff);
      return text;
    case 1:  // a span deleted
      return text.erase(std::min(at, text.size()), 1 + Below(rng, 24));
    case 2:  // a token put in
      return text.insert(at, Pick(rng, kTokens));
    case 3:
    case 4:
      return ReplaceValue(rng, text);
    case 5: {  // a line duplicated (a duplicate key, an extra list item)
      std::vector<std::string> lines = Lines(text);
      if (lines.empty()) return text;
      const size_t i = Below(rng, lines.size());
      lines.insert(lines.begin() + static_cast<long>(i), lines[i]);
      return Joined(lines);
    }
    case 6: {  // a line deleted, or two swapped
      std::vector<std::string> lines = Lines(text);
      if (lines.size() < 2) return text;
      const size_t i = Below(rng, lines.size()), j = Below(rng, lines.size());
      if (rng.Uniform() < 0.5) lines.erase(lines.begin() + static_cast<long>(i));
      else std::swap(lines[i], lines[j]);
      return Joined(lines);
    }
    case 7: {  // a line re-indented
      std::vector<std::string> lines = Lines(text);
      if (lines.empty()) return text;
      std::string& line = lines[Below(rng, lines.size())];
      if (rng.Uniform() < 0.5) line = "  " + line;
      else if (line.rfind("  ", 0) == 0) line = line.substr(2);
      return Joined(lines);
    }
    case 8: {  // deep or long: nesting, a long scalar
      const size_t n = 1 + Below(rng, 2000);
      return rng.Uniform() < 0.5 ? text.insert(at, std::string(n, '[') + std::string(n, ']'))
                                 : text.insert(at, std::string(n * 8, 'a'));
    }
    default:  // a bit flipped
      if (!text.empty()) text[Below(rng, text.size())] ^= static_cast<char>(1 << Below(rng, 8));
      return text;
  }
}

// A problem names a file, then a key path (or the file's root) or a line: "F: a.b.0.c: what",
// "F: (root): what", "F:12: YAML syntax error: what". A key is what the file holds, odd
// characters, spaces and colons and all (an unknown key as it was written).
bool NamesFileAndKey(const std::string& problem) {
  // By hand: std::regex recurses per character and overflows the stack on a long key.
  if (problem.empty() || problem[0] != '/') return false;
  const size_t colon = problem.find(':');
  if (colon == std::string::npos) return false;
  const std::string rest = problem.substr(colon + 1);  // "12: what" or " key: what"
  const size_t digits = rest.find_first_not_of("0123456789");
  if (digits > 0 && digits != std::string::npos && rest.compare(digits, 2, ": ") == 0) return rest.size() > digits + 2;
  if (rest.size() < 2 || rest[0] != ' ') return false;
  const size_t after_key = rest.find(": ", 2);
  return after_key != std::string::npos && rest.size() > after_key + 2;
}

struct Outcome {
  bool pass{true};
  bool accepted{false};
  std::string why;
};

// Loads what `file` (already mutated in place) is part of, as heli-hil would.
void Load(const CorpusFile& file, const fs::path& work) {
  using heli::hil::LoadRunConfig;
  switch (file.kind) {
    case Kind::kScenario: {
      const heli::hil::RunConfig config = LoadRunConfig(file.path.string(), {});
      heli::hil::CheckCriteriaNames(config.criteria, file.path.string());
      // Accepted: its resolved configuration is itself a scenario that loads (config.yaml).
      try {
        LoadRunConfig(heli::config::Document::Parse(heli::hil::ResolvedYaml(config), "config.yaml"),
                      file.path.parent_path().string(), {});
      } catch (const heli::config::ConfigError& e) {
        throw std::runtime_error("accepted, but its resolved configuration does not load again: " + e.problems()[0]);
      }
      return;
    }
    case Kind::kScene: {
      // A scenario naming it, beside the scenarios.
      const fs::path scenario = work / "scenarios" / "fuzz_scene.yaml";
      WriteFile(scenario, "seed: 1\nduration_s: 1\nscene: " + fs::relative(file.path, scenario.parent_path()).string() +
                              "\ninitial: {altitude_m: 20}\n");
      LoadRunConfig(scenario.string(), {});
      return;
    }
    case Kind::kParameters:  // every run starts from it
      LoadRunConfig((work / "scenarios" / "hover.yaml").string(), {});
      return;
    case Kind::kCampaign: {
      const heli::campaign::CampaignFile campaign = heli::campaign::LoadCampaignFile(file.path.string());
      const std::vector<heli::campaign::PlannedRun> runs = heli::campaign::PlanRuns(campaign, {});
      // The first few runs' configurations, as the batch checks every one before it starts
      // (all of a million would only measure the loader's speed).
      for (size_t i = 0; i < std::min<size_t>(runs.size(), 3); ++i) LoadRunConfig(runs[i].scenario, runs[i].sets);
      return;
    }
  }
}

Outcome Try(const CorpusFile& file, const fs::path& work) {
  try {
    Load(file, work);
    return {true, true, ""};
  } catch (const heli::config::ConfigError& e) {
    if (e.problems().empty()) return {false, false, "a ConfigError with no problem in it"};
    for (const std::string& p : e.problems()) {
      if (!NamesFileAndKey(p)) return {false, false, "a problem that names no file and key: '" + p + "'"};
    }
    return {};
  } catch (const std::exception& e) {
    return {false, false, std::string("not a ConfigError (heli-hil would exit 4): ") + e.what()};
  }
}

// The input under way, for the crash handler: it names it (async-signal-safe: write only).
char g_current[512] = "";

void OnCrash(int signal_number) {
  const char* what = "heli-fuzz: crashed (signal) on ";
  (void)!write(STDERR_FILENO, what, std::strlen(what));
  (void)!write(STDERR_FILENO, g_current, std::strlen(g_current));
  (void)!write(STDERR_FILENO, "\n", 1);
  signal(signal_number, SIG_DFL);
  raise(signal_number);
}

void NameForCrash(long input, const fs::path& path) {
  std::snprintf(g_current, sizeof g_current, "input %ld, held by %s", input, path.c_str());
}

// Ends the program when one input takes longer than `hang_s`, naming it.
class Watchdog {
 public:
  explicit Watchdog(double hang_s) : hang_s_(hang_s), thread_([this] { Watch(); }) {}
  ~Watchdog() {
    done_ = true;
    thread_.join();
  }
  void Start(long input, const fs::path& path) {
    path_ = path.string();
    input_ = input;
    started_ns_ = Now();
  }
  void Stop() { started_ns_ = 0; }

 private:
  static long Now() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch()).count();
  }
  void Watch() {
    while (!done_) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      const long started = started_ns_;
      if (started != 0 && (Now() - started) * 1e-9 > hang_s_) {
        std::fprintf(stderr, "heli-fuzz: input %ld hangs (over %.0f s): %s holds it\n", input_.load(), hang_s_,
                     path_.c_str());
        std::_Exit(3);
      }
    }
  }
  double hang_s_;
  std::atomic<bool> done_{false};
  std::atomic<long> started_ns_{0}, input_{0};
  std::string path_;
  std::thread thread_;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"heli-fuzz: a seeded mutation fuzzer of heli-hil's loaders"};
  long inputs = 100000, first = 0;
  std::uint64_t seed = 1;
  double hang_s = 10;
  std::string work_dir = (fs::temp_directory_path() / ("heli_fuzz_" + std::to_string(getpid()))).string();
  std::string source = HELI_SOURCE_DIR;
  app.add_option("--inputs", inputs, "inputs to try")->check(CLI::PositiveNumber);
  app.add_option("--first", first, "the first input's index (replay: --first i --inputs 1)")->check(CLI::NonNegativeNumber);
  app.add_option("--seed", seed, "the fuzzer's seed");
  app.add_option("--hang-s", hang_s, "an input taking longer is a hang")->check(CLI::PositiveNumber);
  app.add_option("--work", work_dir, "the folder for the data copy and the failing inputs (removed when all pass)");
  CLI11_PARSE(app, argc, argv);

  const fs::path work = fs::absolute(work_dir);
  const fs::path data = work / "data";
  std::vector<CorpusFile> corpus = MakeCorpus(heli::hil::DataDir(), source, data);
  setenv("HELI_DATA_DIR", data.c_str(), 1);  // the parameter files are loaded from the copy
  fs::create_directories(work / "failures");
  // On a stack of its own: a stack overflow (deep recursion) is a crash to name too.
  static std::vector<char> crash_stack(1 << 16);
  stack_t alternate{};
  alternate.ss_sp = crash_stack.data();
  alternate.ss_size = crash_stack.size();
  sigaltstack(&alternate, nullptr);
  struct sigaction on_crash {};
  on_crash.sa_handler = OnCrash;
  on_crash.sa_flags = SA_ONSTACK;
  for (const int crash : {SIGSEGV, SIGABRT, SIGBUS, SIGFPE, SIGILL}) sigaction(crash, &on_crash, nullptr);
  const auto start = std::chrono::steady_clock::now();
  long failures = 0, accepted = 0;
  Watchdog watchdog(hang_s);
  for (long i = first; i < first + inputs; ++i) {
    Rng rng = Rng::ForStream(seed, "fuzz.input." + std::to_string(i));
    const CorpusFile& file = corpus[Below(rng, corpus.size())];
    std::string text = file.text;
    for (size_t n = 1 + Below(rng, 4); n > 0; --n) text = MutateOnce(rng, text);
    WriteFile(file.path, text);
    NameForCrash(i, file.path);
    watchdog.Start(i, file.path);
    const Outcome outcome = Try(file, data);
    watchdog.Stop();
    accepted += outcome.accepted ? 1 : 0;
    if (!outcome.pass) {
      const fs::path kept = work / "failures" / ("input_" + std::to_string(i) + "_" + file.path.filename().string());
      WriteFile(kept, text);
      std::fprintf(stderr, "heli-fuzz: input %ld (%s, kept as %s): %s\n", i, fs::relative(file.path, data).c_str(),
                   kept.c_str(), outcome.why.c_str());
      ++failures;
    }
    WriteFile(file.path, file.text);
    if ((i - first + 1) % 10000 == 0) {
      std::printf("heli-fuzz: %ld inputs, %ld failing\n", i - first + 1, failures);
      std::fflush(stdout);
    }
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("heli-fuzz: %ld inputs from %zu files (seed %llu) in %.0f s: %ld accepted, %ld rejected, %ld failing\n",
              inputs, corpus.size(), static_cast<unsigned long long>(seed), seconds, accepted, inputs - accepted - failures,
              failures);
  if (failures == 0) fs::remove_all(work);
  return failures == 0 ? 0 : 1;
}
