#pragma once
// Strict YAML configuration. Structs list their fields once, in a `Visit` member:
//
//   template <class V> void Visit(V& v) { v("radius", radius); v("omega", omega); }
//
// and the same list serves loading (Reader), saving (Writer) and `--set path=value`
// overrides (Document::Set). An unknown key is an error naming its full path; every problem
// of a file is reported at once. This header and config.cpp are the only places that know
// about yaml-cpp (only config.cpp includes it).
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace heli::config {

/// Bad configuration input: every problem found, each naming the file and key path.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(std::vector<std::string> problems);
  const std::vector<std::string>& problems() const { return problems_; }

 private:
  std::vector<std::string> problems_;
};

/// A parsed YAML file (or text), with its name for messages.
class Document {
 public:
  /// Reads and parses a file; a missing file or a syntax error is a ConfigError.
  static Document Load(const std::string& path);
  /// Parses text; `name` is used in messages.
  static Document Parse(const std::string& text, const std::string& name);

  const std::string& name() const;
  /// Sets `path` (dots between keys, list indices as numbers: "criteria.0.max") to `value`
  /// parsed as YAML; intermediate maps are created.
  void Set(const std::string& path, const std::string& value);
  /// Applies command-line overrides, each "path=value" (as Set).
  void SetAll(const std::vector<std::string>& path_equals_value);
  /// The scalar at a top-level key, if there is one (what it holds decides how the rest of
  /// the file is read, as a scenario's scene file does; a Reader checks it in its turn).
  std::optional<std::string> TopLevelScalar(const std::string& key) const;

  struct Impl;
  std::shared_ptr<Impl> impl() const { return impl_; }

 private:
  std::shared_ptr<Impl> impl_;
};

class Reader;
class Writer;

template <class T>
concept Visitable = requires(T& t, Reader& r) { t.Visit(r); };

/// Reads a document into a struct: present keys overwrite, absent keys keep their values.
class Reader {
 public:
  /// Reads at `root_path` ("" for the whole document) of `doc`.
  explicit Reader(const Document& doc, const std::string& root_path = "");
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  void operator()(const char* key, double& value);
  void operator()(const char* key, int& value);
  void operator()(const char* key, std::int64_t& value);
  void operator()(const char* key, std::uint64_t& value);
  void operator()(const char* key, bool& value);
  void operator()(const char* key, std::string& value);
  void operator()(const char* key, Eigen::Vector3d& value);
  void operator()(const char* key, Eigen::Vector2d& value);
  void operator()(const char* key, std::vector<double>& value);
  void operator()(const char* key, std::vector<std::string>& value);  ///< a list of scalars, as written
  void operator()(const char* key, std::optional<double>& value);  ///< absent stays unset
  /// Any other optional scalar or vector (a flag, a position): absent stays unset.
  template <class T>
    requires(!Visitable<T>)
  void operator()(const char* key, std::optional<T>& value) {
    if (!Present(key)) return;
    T x{};
    (*this)(key, x);
    value = x;
  }

  template <Visitable T>
  void operator()(const char* key, T& sub) {
    if (EnterMap(key)) {
      sub.Visit(*this);
      LeaveMap();
    }
  }
  /// An optional sub-struct: set (from its defaults) only where the key is present.
  template <Visitable T>
  void operator()(const char* key, std::optional<T>& sub) {
    if (!Present(key)) return;
    T x{};
    (*this)(key, x);
    sub = std::move(x);
  }

  template <Visitable T>
  void operator()(const char* key, std::vector<T>& list) {
    const int n = EnterList(key);
    if (n < 0) return;
    list.assign(static_cast<size_t>(n), T{});
    for (int i = 0; i < n; ++i) {
      if (EnterItem(i)) {
        list[static_cast<size_t>(i)].Visit(*this);
        LeaveMap();
      }
    }
    LeaveList();
  }

  /// Reads the whole node at the root into `obj`; throws ConfigError listing every problem.
  template <Visitable T>
  void ReadRoot(T& obj) {
    if (BeginRoot()) {
      obj.Visit(*this);
      LeaveMap();
    }
    Finish();
  }

 private:
  bool Present(const char* key);
  bool BeginRoot();
  bool EnterMap(const char* key);
  void LeaveMap();
  int EnterList(const char* key);
  bool EnterItem(int index);
  void LeaveList();
  void Finish();
  template <int N>
  void ReadFixedVector(const char* key, Eigen::Matrix<double, N, 1>& value);

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Writes a struct as YAML (the fully resolved configuration of a run).
class Writer {
 public:
  Writer();
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  void operator()(const char* key, const double& value);
  void operator()(const char* key, const int& value);
  void operator()(const char* key, const std::int64_t& value);
  void operator()(const char* key, const std::uint64_t& value);
  void operator()(const char* key, const bool& value);
  void operator()(const char* key, const std::string& value);
  void operator()(const char* key, const Eigen::Vector3d& value);
  void operator()(const char* key, const Eigen::Vector2d& value);
  void operator()(const char* key, const std::vector<double>& value);
  void operator()(const char* key, const std::vector<std::string>& value);
  void operator()(const char* key, const std::optional<double>& value);  ///< unset: omitted
  template <class T>
  void operator()(const char* key, const std::optional<T>& value) {
    if (value) (*this)(key, *value);
  }

  template <class T>
    requires requires(T& t, Writer& w) { t.Visit(w); }
  void operator()(const char* key, const T& sub) {
    BeginMap(key);
    const_cast<T&>(sub).Visit(*this);  // Visit only reads through a Writer
    EndMap();
  }

  template <class T>
    requires requires(T& t, Writer& w) { t.Visit(w); }
  void operator()(const char* key, const std::vector<T>& list) {
    BeginList(key);
    for (const T& item : list) {
      BeginMap(nullptr);
      const_cast<T&>(item).Visit(*this);
      EndMap();
    }
    EndList();
  }

  /// The YAML text of `obj` as the document root.
  template <class T>
  static std::string ToYaml(const T& obj) {
    Writer w;
    w.BeginMap(nullptr);
    const_cast<T&>(obj).Visit(w);
    w.EndMap();
    return w.Text();
  }

 private:
  void BeginMap(const char* key);
  void EndMap();
  void BeginList(const char* key);
  void EndList();
  std::string Text() const;

  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Collects validation problems as "key.path: what was expected".
class Problems {
 public:
  /// Records `message` for `key` unless `ok`.
  void Require(bool ok, const std::string& key, const std::string& message);
  /// Adds a sub-struct's problems under `prefix`.
  void Nest(const std::string& prefix, const std::vector<std::string>& sub);
  /// Adds the problems of what is visited at this level (a base struct's keys) as they are.
  void Include(const std::vector<std::string>& same_level) { list_.insert(list_.end(), same_level.begin(), same_level.end()); }
  std::vector<std::string> Take() { return std::move(list_); }

 private:
  std::vector<std::string> list_;
};

/// The shortest text that reads back as the same double.
std::string ExactText(double value);

/// Throws ConfigError with every problem of `problems`, each prefixed with `file`.
void ThrowIfAny(const std::string& file, const std::vector<std::string>& problems);

/// Reads `doc` (at `root_path`) into `obj`, then validates it; throws ConfigError naming the
/// document for any problem.
template <class T>
void Load(const Document& doc, T& obj, const std::string& root_path = "") {
  Reader reader(doc, root_path);
  reader.ReadRoot(obj);
  ThrowIfAny(doc.name(), obj.Validate());
}

}  // namespace heli::config
