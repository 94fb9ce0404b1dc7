#include "core/config.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <optional>

namespace heli::config {
namespace {

using ::testing::HasSubstr;

struct Inner {
  double gain{1.0};
  int count{3};
  template <class V>
  void Visit(V& v) { v("gain", gain); v("count", count); }
  std::vector<std::string> Validate() const {
    Problems p;
    p.Require(gain > 0, "gain", "must be > 0");
    return p.Take();
  }
};

struct Item {
  std::string metric;
  std::optional<double> max;
  template <class V>
  void Visit(V& v) { v("metric", metric); v("max", max); }
};

struct Outer {
  std::string name{"x"};
  bool flag{false};
  Eigen::Vector3d offset{0, 0, 0};
  Inner inner;
  std::vector<Item> items;
  template <class V>
  void Visit(V& v) {
    v("name", name); v("flag", flag); v("offset", offset); v("inner", inner); v("items", items);
  }
  std::vector<std::string> Validate() const {
    Problems p;
    p.Nest("inner", inner.Validate());
    return p.Take();
  }
};

std::vector<std::string> ProblemsOf(const std::string& yaml) {
  Outer o;
  try {
    Load(Document::Parse(yaml, "test.yaml"), o);
  } catch (const ConfigError& e) {
    return e.problems();
  }
  return {};
}

TEST(ConfigTest, ReadsPresentKeysAndKeepsDefaults) {
  // GIVEN a document setting some keys
  Outer o;
  Load(Document::Parse("name: hover\ninner: {gain: 2.5}\noffset: [1, 2, 3]\nitems: [{metric: m, max: 0.3}]\n", "t.yaml"), o);
  // THEN those are read and the others keep their defaults
  EXPECT_EQ(o.name, "hover");
  EXPECT_DOUBLE_EQ(o.inner.gain, 2.5);
  EXPECT_EQ(o.inner.count, 3);
  EXPECT_EQ(o.offset, Eigen::Vector3d(1, 2, 3));
  ASSERT_EQ(o.items.size(), 1u);
  EXPECT_EQ(o.items[0].max, std::optional<double>(0.3));
}

TEST(ConfigTest, UnknownKeyNamesFileAndFullPath) {
  EXPECT_THAT(ProblemsOf("inner: {gian: 2}\n"), ::testing::ElementsAre(HasSubstr("test.yaml: inner.gian: unknown key")));
  EXPECT_THAT(ProblemsOf("items: [{metric: m, mx: 1}]\n"), ::testing::ElementsAre(HasSubstr("items.0.mx: unknown key")));
}

TEST(ConfigTest, WrongTypeNamesKeyAndExpectation) {
  EXPECT_THAT(ProblemsOf("inner: {count: many}\n"),
              ::testing::ElementsAre(HasSubstr("inner.count: expected an integer, got 'many'")));
  EXPECT_THAT(ProblemsOf("offset: [1, 2]\n"), ::testing::ElementsAre(HasSubstr("offset: expected a list of 3 numbers")));
  EXPECT_THAT(ProblemsOf("inner: 5\n"), ::testing::ElementsAre(HasSubstr("inner: expected a map of keys")));
}

TEST(ConfigTest, AListKeyWithNothingAfterItIsAnEmptyListAndTheRestIsStillRead) {
  // Found by the loaders' fuzzer: `items:` alone (a null) once popped the root's frame, and
  // reading on crashed. A duplicate of it after is still reported, and keys after it are read.
  EXPECT_THAT(ProblemsOf("items:\nitems:\n  - {metric: m}\nnme: x\n"),
              ::testing::UnorderedElementsAre(HasSubstr("test.yaml: items: duplicate key"),
                                              HasSubstr("test.yaml: nme: unknown key")));
  Outer o;
  o.items = {Item{}};
  Load(Document::Parse("items:\nname: after\n", "t.yaml"), o);
  EXPECT_TRUE(o.items.empty());
  EXPECT_EQ(o.name, "after");
}

TEST(ConfigTest, OutOfRangeValueIsReportedByValidate) {
  EXPECT_THAT(ProblemsOf("inner: {gain: -1}\n"), ::testing::ElementsAre(HasSubstr("test.yaml: inner.gain: must be > 0")));
}

TEST(ConfigTest, ReportsEveryProblemAtOnce) {
  EXPECT_EQ(ProblemsOf("nme: a\ninner: {gian: 1, count: x}\n").size(), 3u);
}

TEST(ConfigTest, MissingFileAndSyntaxErrorNameTheFile) {
  EXPECT_THROW(
      {
        try {
          Document::Load("/nonexistent/scenario.yaml");
        } catch (const ConfigError& e) {
          EXPECT_THAT(e.what(), HasSubstr("/nonexistent/scenario.yaml: file not found"));
          throw;
        }
      },
      ConfigError);
  EXPECT_THROW(Document::Parse("a: [1, 2\n", "broken.yaml"), ConfigError);
}

TEST(ConfigTest, SetOverridesNestedKeysAndListItems) {
  // GIVEN a document and overrides by path
  Document doc = Document::Parse("inner: {gain: 1}\nitems: [{metric: m, max: 1}]\n", "t.yaml");
  doc.Set("inner.gain", "4");
  doc.Set("items.0.max", "0.001");
  doc.Set("name", "set");
  Outer o;
  Load(doc, o);
  // THEN the struct sees the overridden values
  EXPECT_DOUBLE_EQ(o.inner.gain, 4);
  EXPECT_EQ(o.items[0].max, std::optional<double>(0.001));
  EXPECT_EQ(o.name, "set");
  EXPECT_THROW(doc.Set("items.5.max", "1"), ConfigError);
}

TEST(ConfigTest, SetOfAVectorsComponentWhereTheFileHasNoListChangesThatComponentOnly) {
  // GIVEN a struct whose vector has values read before, and a document without the vector
  Outer o;
  o.offset = Eigen::Vector3d(1, 2, 3);
  Document doc = Document::Parse("name: y\n", "t.yaml");
  // WHEN two components are set by index
  doc.Set("offset.2", "-0.5");
  doc.Set("offset.0", "7");
  Load(doc, o);
  // THEN those change and the other keeps its value
  EXPECT_EQ(o.offset, Eigen::Vector3d(7, 2, -0.5));
  // AND an index past the vector, or a value that is not a number, is named
  EXPECT_THAT(ProblemsOf("offset: {3: 1}\n"), ::testing::ElementsAre(HasSubstr("offset.3: expected a component index 0..2")));
  EXPECT_THAT(ProblemsOf("offset: {1: x}\n"), ::testing::ElementsAre(HasSubstr("offset.1: expected a number")));
  EXPECT_THAT(ProblemsOf("offset: {99999999999999999999999: 1}\n"), ::testing::ElementsAre(HasSubstr("component index")));
}

TEST(ConfigTest, WrittenYamlReadsBackToTheSameValues) {
  // GIVEN a struct with non-round values
  Outer o;
  o.name = "round trip";
  o.inner.gain = 0.1 + 0.2;  // not exactly representable in short decimal
  o.offset = Eigen::Vector3d(1e-7, -2.5, 3);
  o.items = {{"a", 0.3}, {"b", std::nullopt}};
  // WHEN written and read back
  Outer back;
  Load(Document::Parse(Writer::ToYaml(o), "written.yaml"), back);
  // THEN every value is bit-identical
  EXPECT_EQ(back.name, o.name);
  EXPECT_EQ(back.inner.gain, o.inner.gain);
  EXPECT_EQ(back.offset, o.offset);
  ASSERT_EQ(back.items.size(), 2u);
  EXPECT_EQ(back.items[1].max, std::nullopt);
}

// Lists of scalars kept as written, and a sub-struct that is there only when its key is.
struct Options {
  std::vector<std::string> names;
  std::optional<Inner> tuned;
  template <class V>
  void Visit(V& v) { v("names", names); v("tuned", tuned); }
  std::vector<std::string> Validate() const { return {}; }
};

TEST(ConfigTest, ScalarListsAndOptionalSubStructsReadAndWriteBack) {
  Options absent;
  Load(Document::Parse("names: [../scenes/grass.yaml, 12.5, yes]\n", "o.yaml"), absent);
  EXPECT_EQ(absent.names, (std::vector<std::string>{"../scenes/grass.yaml", "12.5", "yes"}));
  EXPECT_FALSE(absent.tuned.has_value());
  Options present;
  Load(Document::Parse("tuned: {count: 5}\n", "o.yaml"), present);
  ASSERT_TRUE(present.tuned.has_value());
  EXPECT_EQ(present.tuned->count, 5);
  EXPECT_EQ(present.tuned->gain, 1.0);  // its own default
  Options back;
  Load(Document::Parse(Writer::ToYaml(present), "written.yaml"), back);
  EXPECT_EQ(back.tuned->count, 5);
  Options bad;
  EXPECT_THROW(Load(Document::Parse("names: [[1, 2]]\ntuned: {speed: 1}\n", "o.yaml"), bad), ConfigError);
}

}  // namespace
}  // namespace heli::config
