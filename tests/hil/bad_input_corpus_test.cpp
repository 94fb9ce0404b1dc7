// The bad-input corpus, tests/bad_input/ (its README.md): every file a scenario with one
// defect, run through the real command line. Each must stop at loading with exit code 2, a
// message that names the file and then the key path, no crash, and no run folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "cli_support.h"

namespace heli::hil {
namespace {

namespace fs = std::filesystem;
using namespace heli::hil::testing;

constexpr int kExitBadInput = 2;
/// The issue asks for at least this many cases (it counts the files; the manifest's absent one is extra).
constexpr size_t kMinCases = 30;
/// What a crash or a broken check prints, whatever the exit code says.
const char* const kCrashSigns[] = {"terminate called", "Assertion", "Segmentation fault", "AddressSanitizer",
                                   "runtime error:", "core dumped"};

const fs::path kCorpus = fs::path(HELI_SOURCE_DIR) / "tests" / "bad_input";

struct CorpusCase {
  std::string name;                   ///< the file's stem: the test's name
  fs::path scenario;                  ///< the case (absent for a missing file)
  fs::path named;                     ///< the file the message must name
  std::vector<std::string> expected;  ///< texts that must follow that name on a line of the output
  std::string set;                    ///< a --set override, or ""
};

void PrintTo(const CorpusCase& c, std::ostream* os) { *os << c.name; }

std::string Trim(const std::string& s) {
  const size_t first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return "";
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// expect.txt: "NAME: TEXT" lines, for the files that cannot carry a comment.
std::map<std::string, std::vector<std::string>> ReadManifest() {
  std::map<std::string, std::vector<std::string>> manifest;
  std::ifstream in(kCorpus / "expect.txt");
  for (std::string line; std::getline(in, line);) {
    const size_t colon = line.find(": ");
    if (line.empty() || line[0] == '#' || colon == std::string::npos) continue;
    manifest[Trim(line.substr(0, colon))].push_back(Trim(line.substr(colon + 2)));
  }
  return manifest;
}

// The directives of a case's leading comment lines: "# expect: TEXT", "# file: PATH", "# set: P=V".
void ReadDirectives(CorpusCase& c) {
  std::ifstream in(c.scenario);
  for (std::string line; std::getline(in, line) && !line.empty() && line[0] == '#';) {
    const std::string body = Trim(line.substr(1));
    auto value = [&body](const std::string& key) -> std::optional<std::string> {
      if (body.rfind(key + ":", 0) != 0) return std::nullopt;
      return Trim(body.substr(key.size() + 1));
    };
    if (const auto text = value("expect")) c.expected.push_back(*text);
    if (const auto file = value("file")) c.named = (kCorpus / *file).lexically_normal();
    if (const auto set = value("set")) c.set = *set;
  }
}

std::vector<CorpusCase> LoadCorpus() {
  const auto manifest = ReadManifest();
  std::vector<CorpusCase> cases;
  for (const auto& entry : fs::directory_iterator(kCorpus)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".yaml") continue;
    CorpusCase c{entry.path().stem().string(), entry.path(), entry.path(), {}, ""};
    const auto listed = manifest.find(entry.path().filename().string());
    if (listed != manifest.end()) {
      c.expected = listed->second;
    } else {
      ReadDirectives(c);
    }
    cases.push_back(c);
  }
  for (const auto& [file, expected] : manifest) {
    const fs::path path = kCorpus / file;
    if (!fs::exists(path)) cases.push_back({path.stem().string(), path, path, expected, ""});
  }
  std::sort(cases.begin(), cases.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return cases;
}

// A line of `output` that names `file` and, after it, contains `text`.
bool NamesFileThen(const std::string& output, const std::string& file, const std::string& text) {
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const size_t at = line.find(file);
    if (at != std::string::npos && line.find(text, at + file.size()) != std::string::npos) return true;
  }
  return false;
}

TEST(BadInputCorpusTest, HoldsEnoughCasesEachWithAnExpectation) {
  const std::vector<CorpusCase> cases = LoadCorpus();
  const size_t files = std::count_if(cases.begin(), cases.end(), [](const auto& c) { return fs::exists(c.scenario); });
  EXPECT_GE(files, kMinCases);
  for (const CorpusCase& c : cases) {
    // A case without an expectation cannot fail.
    EXPECT_FALSE(c.expected.empty()) << c.scenario << ": no '# expect:' line and not in expect.txt";
  }
}

class BadInputCorpusTest : public ::testing::TestWithParam<CorpusCase> {};

TEST_P(BadInputCorpusTest, NamesFileAndKeyAndExitsTwoWithoutRunFolder) {
  // GIVEN a corpus file with one defect
  const CorpusCase& c = GetParam();
  ASSERT_FALSE(c.expected.empty()) << c.scenario;
  const fs::path out = TempDir("corpus_" + c.name) / "run";
  // WHEN it is run
  const CliResult r = RunCli("run '" + c.scenario.string() + "' --out '" + out.string() + "'" +
                             (c.set.empty() ? "" : " --set '" + c.set + "'"));
  // THEN exit code 2, no crash, a message naming the file and then the key, and no run folder
  EXPECT_EQ(r.exit_code, kExitBadInput) << r.output;
  for (const char* sign : kCrashSigns) EXPECT_THAT(r.output, ::testing::Not(::testing::HasSubstr(sign)));
  for (const std::string& text : c.expected) {
    EXPECT_TRUE(NamesFileThen(r.output, c.named.string(), text))
        << "expected a line naming " << c.named << " and then '" << text << "'; got:\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(out.string() + ".partial"));
  fs::remove_all(out.parent_path());
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputCorpusTest, ::testing::ValuesIn(LoadCorpus()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace heli::hil
