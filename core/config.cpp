// The one file in the tree that includes yaml-cpp.
#include "core/config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <limits>
#include <set>
#include <sstream>

namespace heli::config {
namespace {

std::string Join(const std::vector<std::string>& lines) {
  std::string out;
  for (const std::string& line : lines) out += (out.empty() ? "" : "\n") + line;
  return out;
}

std::string JoinPath(const std::string& parent, const std::string& key) {
  return parent.empty() ? key : parent + "." + key;
}

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string part;
  while (std::getline(ss, part, '.')) parts.push_back(part);
  return parts;
}

bool IsIndex(const std::string& s) {
  return !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

ConfigError::ConfigError(std::vector<std::string> problems)
    : std::runtime_error(Join(problems)), problems_(std::move(problems)) {}

// ----------------------------------------------------------------------------- Document

struct Document::Impl {
  std::string name;
  YAML::Node root;
};

namespace {

YAML::Node ParseYaml(const std::string& text, const std::string& name) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError({name + ":" + std::to_string(e.mark.line + 1) + ": YAML syntax error: " + e.msg});
  }
}

// YAML allows no control characters but tab, line feed and carriage return; yaml-cpp would
// read a binary file as one odd scalar.
bool IsText(const std::string& text) {
  return std::none_of(text.begin(), text.end(), [](char c) {
    const auto byte = static_cast<unsigned char>(c);
    return (byte < 0x20 && c != '\t' && c != '\n' && c != '\r') || byte == 0x7f;
  });
}

}  // namespace

Document Document::Load(const std::string& path) {
  std::error_code ec;  // a name too long, a folder without access: not found, not an exception
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw ConfigError({path + ": file not found (expected a YAML file)"});
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!IsText(text.str())) throw ConfigError({path + ": (root): not a text file (expected YAML)"});
  Document doc;
  doc.impl_ = std::make_shared<Impl>();
  doc.impl_->name = path;
  doc.impl_->root = ParseYaml(text.str(), path);
  // A file with nothing in it (or only comments) is a mistake, not a file of defaults.
  if (doc.impl_->root.IsNull()) throw ConfigError({path + ": (root): the file is empty (expected a map of keys)"});
  return doc;
}

Document Document::Parse(const std::string& text, const std::string& name) {
  Document doc;
  doc.impl_ = std::make_shared<Impl>();
  doc.impl_->name = name;
  doc.impl_->root = ParseYaml(text, name);
  if (doc.impl_->root.IsNull()) doc.impl_->root = YAML::Node(YAML::NodeType::Map);
  return doc;
}

const std::string& Document::name() const { return impl_->name; }

std::optional<std::string> Document::TopLevelScalar(const std::string& key) const {
  const YAML::Node& root = impl_->root;
  if (!root.IsMap() || !root[key] || !root[key].IsScalar()) return std::nullopt;
  return root[key].Scalar();
}

void Document::Set(const std::string& path, const std::string& value) {
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError({"--set " + path + "=" + value + ": value is not valid YAML: " + e.msg});
  }
  const std::vector<std::string> parts = SplitPath(path);
  if (parts.empty()) throw ConfigError({"--set: empty key path"});
  // yaml-cpp nodes are handles: walking with operator[] on copies edits the tree in place.
  YAML::Node node = impl_->root;
  for (size_t i = 0; i < parts.size(); ++i) {
    const std::string& part = parts[i];
    const bool last = i + 1 == parts.size();
    if (node.IsSequence() && IsIndex(part)) {
      const size_t index = std::stoul(part);
      if (index >= node.size()) {
        throw ConfigError({"--set " + path + ": index " + part + " is past the end of a list of " +
                           std::to_string(node.size())});
      }
      if (last) {
        node[index] = parsed;
        return;
      }
      YAML::Node next = node[index];
      node.reset(next);
      continue;
    }
    if (!node.IsMap() && !node.IsNull()) {
      throw ConfigError({"--set " + path + ": '" + part + "' is not inside a map"});
    }
    if (last) {
      node[part] = parsed;
      return;
    }
    if (!node[part]) node[part] = YAML::Node(YAML::NodeType::Map);
    YAML::Node next = node[part];
    node.reset(next);
  }
}

void Document::SetAll(const std::vector<std::string>& path_equals_value) {
  // Problems found later may come from an override: the messages say so.
  if (!path_equals_value.empty()) impl_->name += " (with --set)";
  for (const std::string& item : path_equals_value) {
    const size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError({"--set " + item + ": expected path=value"});
    Set(item.substr(0, eq), item.substr(eq + 1));
  }
}

// ------------------------------------------------------------------------------- Reader

struct Reader::Impl {
  struct Frame {
    YAML::Node node;
    std::string path;
    std::set<std::string> used;
    bool is_list{false};
  };
  std::string file;
  YAML::Node start;
  std::string start_path;
  std::vector<Frame> stack;
  std::vector<std::string> problems;

  void Problem(const std::string& path, const std::string& what) {
    problems.push_back(file + ": " + (path.empty() ? "(root)" : path) + ": " + what);
  }

  // The child `key` of the current map, or an invalid node; marks the key as used.
  YAML::Node Child(const char* key, std::string* path_out) {
    Frame& top = stack.back();
    *path_out = JoinPath(top.path, key);
    top.used.insert(key);
    const YAML::Node& map = top.node;  // const access never inserts
    return map[key];
  }

  template <class T>
  bool Scalar(const char* key, T& value, const char* expected) {
    std::string path;
    const YAML::Node child = Child(key, &path);
    if (!child) return false;
    if (!child.IsScalar()) {
      Problem(path, std::string("expected ") + expected);
      return false;
    }
    try {
      value = child.as<T>();
    } catch (const YAML::Exception&) {
      Problem(path, std::string("expected ") + expected + ", got '" + child.Scalar() + "'");
      return false;
    }
    return true;
  }
};

Reader::Reader(const Document& doc, const std::string& root_path) : impl_(std::make_unique<Impl>()) {
  impl_->file = doc.name();
  impl_->start_path = root_path;
  YAML::Node node = doc.impl()->root;
  for (const std::string& part : SplitPath(root_path)) {
    const YAML::Node& parent = node;
    if (!parent.IsMap() || !parent[part]) return;  // absent: nothing to read
    YAML::Node next = parent[part];
    node.reset(next);
  }
  impl_->start = node;
}

Reader::~Reader() = default;

bool Reader::BeginRoot() {
  if (!impl_->start.IsDefined() || impl_->start.IsNull()) return false;
  if (!impl_->start.IsMap()) {
    impl_->Problem(impl_->start_path, "expected a map of keys");
    return false;
  }
  impl_->stack.push_back({impl_->start, impl_->start_path, {}, false});
  return true;
}

bool Reader::EnterMap(const char* key) {
  std::string path;
  const YAML::Node child = impl_->Child(key, &path);
  if (!child || child.IsNull()) return false;
  if (!child.IsMap()) {
    impl_->Problem(path, "expected a map of keys");
    return false;
  }
  impl_->stack.push_back({child, path, {}, false});
  return true;
}

void Reader::LeaveMap() {
  Impl::Frame& top = impl_->stack.back();
  std::set<std::string> seen;
  for (const auto& entry : top.node) {
    if (!entry.first.IsScalar()) {
      impl_->Problem(top.path, "expected a plain name as a key, got a list, a map or nothing");
      continue;
    }
    const std::string key = entry.first.Scalar();
    // yaml-cpp keeps both and finds the first: the second would be ignored without a word.
    if (!seen.insert(key).second) {
      impl_->Problem(JoinPath(top.path, key), "duplicate key");
    } else if (!top.used.count(key)) {
      impl_->Problem(JoinPath(top.path, key), "unknown key");
    }
  }
  impl_->stack.pop_back();
}

int Reader::EnterList(const char* key) {
  std::string path;
  const YAML::Node child = impl_->Child(key, &path);
  if (!child) return -1;
  if (!child.IsNull() && !child.IsSequence()) {
    impl_->Problem(path, "expected a list");
    return -1;
  }
  // A key with nothing after it is an empty list, whose frame LeaveList pops like any other's.
  impl_->stack.push_back({child, path, {}, true});
  if (child.IsNull()) return 0;
  return static_cast<int>(child.size());
}

bool Reader::EnterItem(int index) {
  const Impl::Frame& list = impl_->stack.back();
  const YAML::Node& seq = list.node;
  const YAML::Node item = seq[static_cast<size_t>(index)];
  const std::string path = list.path + "." + std::to_string(index);
  if (!item.IsMap()) {
    impl_->Problem(path, "expected a map of keys");
    return false;
  }
  impl_->stack.push_back({item, path, {}, false});
  return true;
}

void Reader::LeaveList() { impl_->stack.pop_back(); }

void Reader::Finish() {
  if (!impl_->problems.empty()) throw ConfigError(impl_->problems);
}

void Reader::operator()(const char* key, double& value) { impl_->Scalar(key, value, "a number"); }
void Reader::operator()(const char* key, bool& value) { impl_->Scalar(key, value, "true or false"); }
void Reader::operator()(const char* key, std::string& value) { impl_->Scalar(key, value, "a string"); }

void Reader::operator()(const char* key, int& value) {
  std::int64_t wide = value;
  (*this)(key, wide);
  if (wide < std::numeric_limits<int>::min() || wide > std::numeric_limits<int>::max()) {
    impl_->Problem(JoinPath(impl_->stack.back().path, key), "integer out of range");
    return;
  }
  value = static_cast<int>(wide);
}

void Reader::operator()(const char* key, std::int64_t& value) {
  impl_->Scalar(key, value, "an integer");
}

void Reader::operator()(const char* key, std::uint64_t& value) {
  impl_->Scalar(key, value, "a non-negative integer");
}

void Reader::operator()(const char* key, std::vector<double>& value) {
  std::string path;
  const YAML::Node child = impl_->Child(key, &path);
  if (!child) return;
  if (!child.IsSequence()) {
    impl_->Problem(path, "expected a list of numbers");
    return;
  }
  std::vector<double> out;
  for (size_t i = 0; i < child.size(); ++i) {
    try {
      out.push_back(child[i].as<double>());
    } catch (const YAML::Exception&) {
      impl_->Problem(path + "." + std::to_string(i), "expected a number");
      return;
    }
  }
  value = std::move(out);
}

void Reader::operator()(const char* key, std::vector<std::string>& value) {
  std::string path;
  const YAML::Node child = impl_->Child(key, &path);
  if (!child) return;
  if (!child.IsSequence()) {
    impl_->Problem(path, "expected a list");
    return;
  }
  std::vector<std::string> out;
  for (size_t i = 0; i < child.size(); ++i) {
    if (!child[i].IsScalar()) {
      impl_->Problem(path + "." + std::to_string(i), "expected a scalar");
      return;
    }
    out.push_back(child[i].Scalar());
  }
  value = std::move(out);
}

bool Reader::Present(const char* key) {
  std::string path;
  return static_cast<bool>(impl_->Child(key, &path));
}

void Reader::operator()(const char* key, std::optional<double>& value) {
  double x = 0;
  if (impl_->Scalar(key, x, "a number")) value = x;
}

// A fixed-size vector from a YAML list of exactly its size, or some of its components from a map
// of their indices (what `--set key.1=x` makes where the file has no list): those replace the
// value read so far.
template <int N>
void Reader::ReadFixedVector(const char* key, Eigen::Matrix<double, N, 1>& value) {
  std::string path;
  const YAML::Node child = impl_->Child(key, &path);
  if (child && child.IsMap()) {
    for (const auto& entry : child) {
      const std::string index = entry.first.IsScalar() ? entry.first.Scalar() : "";
      const std::string at = path + "." + index;
      if (!IsIndex(index) || index.size() > 1 || std::stoul(index) >= static_cast<size_t>(N)) {
        impl_->Problem(at, "expected a component index 0.." + std::to_string(N - 1) + " of a list of " +
                               std::to_string(N) + " numbers");
        continue;
      }
      try {
        value[static_cast<int>(std::stoul(index))] = entry.second.as<double>();
      } catch (const YAML::Exception&) {
        impl_->Problem(at, "expected a number");
      }
    }
    return;
  }
  std::vector<double> list;
  const size_t before = impl_->problems.size();
  (*this)(key, list);
  if (impl_->problems.size() != before || list.empty()) return;
  if (list.size() != static_cast<size_t>(N)) {
    impl_->Problem(JoinPath(impl_->stack.back().path, key), "expected a list of " + std::to_string(N) + " numbers");
    return;
  }
  for (int i = 0; i < N; ++i) value[i] = list[static_cast<size_t>(i)];
}

void Reader::operator()(const char* key, Eigen::Vector3d& value) { ReadFixedVector<3>(key, value); }

void Reader::operator()(const char* key, Eigen::Vector2d& value) { ReadFixedVector<2>(key, value); }

// ------------------------------------------------------------------------------- Writer

struct Writer::Impl {
  YAML::Emitter out;
};

Writer::Writer() : impl_(std::make_unique<Impl>()) {}
Writer::~Writer() = default;

namespace {
template <class T>
void Emit(YAML::Emitter& out, const char* key, const T& value) {
  out << YAML::Key << key << YAML::Value << value;
}
}  // namespace

std::string ExactText(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

void Writer::operator()(const char* key, const double& value) {
  Emit(impl_->out, key, ExactText(value));
}
void Writer::operator()(const char* key, const int& value) { Emit(impl_->out, key, value); }
void Writer::operator()(const char* key, const std::int64_t& value) {
  Emit(impl_->out, key, static_cast<long long>(value));
}
void Writer::operator()(const char* key, const std::uint64_t& value) {
  Emit(impl_->out, key, static_cast<unsigned long long>(value));
}
void Writer::operator()(const char* key, const bool& value) { Emit(impl_->out, key, value); }
void Writer::operator()(const char* key, const std::string& value) { Emit(impl_->out, key, value); }

void Writer::operator()(const char* key, const std::vector<double>& value) {
  impl_->out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const double x : value) impl_->out << ExactText(x);
  impl_->out << YAML::EndSeq;
}

void Writer::operator()(const char* key, const std::vector<std::string>& value) {
  impl_->out << YAML::Key << key << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const std::string& x : value) impl_->out << x;
  impl_->out << YAML::EndSeq;
}

void Writer::operator()(const char* key, const std::optional<double>& value) {
  if (value) (*this)(key, *value);
}

void Writer::operator()(const char* key, const Eigen::Vector3d& value) {
  (*this)(key, std::vector<double>{value.x(), value.y(), value.z()});
}

void Writer::operator()(const char* key, const Eigen::Vector2d& value) {
  (*this)(key, std::vector<double>{value.x(), value.y()});
}

void Writer::BeginMap(const char* key) {
  if (key) impl_->out << YAML::Key << key << YAML::Value;
  impl_->out << YAML::BeginMap;
}
void Writer::EndMap() { impl_->out << YAML::EndMap; }
void Writer::BeginList(const char* key) {
  impl_->out << YAML::Key << key << YAML::Value << YAML::BeginSeq;
}
void Writer::EndList() { impl_->out << YAML::EndSeq; }
std::string Writer::Text() const { return std::string(impl_->out.c_str()) + "\n"; }

// ----------------------------------------------------------------------------- Problems

void Problems::Require(bool ok, const std::string& key, const std::string& message) {
  if (!ok) list_.push_back(key + ": " + message);
}

void Problems::Nest(const std::string& prefix, const std::vector<std::string>& sub) {
  for (const std::string& p : sub) list_.push_back(prefix + "." + p);
}

void ThrowIfAny(const std::string& file, const std::vector<std::string>& problems) {
  if (problems.empty()) return;
  std::vector<std::string> named;
  for (const std::string& p : problems) named.push_back(file + ": " + p);
  throw ConfigError(named);
}

}  // namespace heli::config
