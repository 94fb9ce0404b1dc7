#pragma once
// Every key of a configuration struct as its Visit declares it: its path, type and value, and
// the values its Validate accepts. The configuration reference (docs/configuration.md, `heli-hil
// config-reference`) is generated from it, so it cannot fall behind the code.
//
// What a key accepts is asked of the code itself: each number, name and vector is set in turn
// to values no parameter is meant to take (NaN, -1e300, -1, 0, 1e300; an unknown name), the
// root struct's Validate is asked, and what it says of that key is kept. A key Validate says
// nothing of accepts any value of its type.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "core/config.h"

namespace heli::config {

/// One key of the reference.
struct KeyDescription {
  std::string path;   ///< dotted; a list's item as "events[].at_s"
  std::string type;   ///< number, integer, flag, name, [x, y, z], [x, y], numbers, names, map, list of maps
  std::string value;  ///< the default as the run's config.yaml writes it; "" when unset (optional)
  bool optional{false};               ///< absent unless set (an event's fields, a fault's kind)
  std::vector<std::string> accepted;  ///< what Validate says of the key when it is wrong
};

class Describer {
 public:
  /// The problems of the root's current values, each "key.path: what was expected".
  using ValidateFn = std::function<std::vector<std::string>()>;

  /// Every key of `root` (a struct with Visit), probing each against `validate`, which checks
  /// `root` as it then is. `root` is left as it was.
  template <Visitable T>
  static std::vector<KeyDescription> Describe(T& root, const ValidateFn& validate) {
    Describer d(validate);
    root.Visit(d);
    return std::move(d.keys_);
  }

  void operator()(const char* key, double& value);
  void operator()(const char* key, int& value);
  void operator()(const char* key, std::int64_t& value);
  void operator()(const char* key, std::uint64_t& value);
  void operator()(const char* key, bool& value);
  void operator()(const char* key, std::string& value);
  void operator()(const char* key, Eigen::Vector3d& value);
  void operator()(const char* key, Eigen::Vector2d& value);
  void operator()(const char* key, std::vector<double>& value);
  void operator()(const char* key, std::vector<std::string>& value);
  void operator()(const char* key, std::optional<double>& value);
  /// Any other optional scalar or vector: described (and probed) as set, then unset again.
  template <class T>
    requires(!Visitable<T>)
  void operator()(const char* key, std::optional<T>& value) {
    const std::optional<T> saved = value;
    value.emplace();
    const std::size_t first = keys_.size();
    (*this)(key, *value);
    if (!saved) Unset(first, true);
    value = saved;
  }

  template <Visitable T>
  void operator()(const char* key, T& sub) {
    Enter(key, key);
    sub.Visit(*this);
    Leave();
  }
  /// An optional sub-struct: its keys as they are when it is set from its defaults.
  template <Visitable T>
  void operator()(const char* key, std::optional<T>& sub) {
    const std::optional<T> saved = sub;
    if (!sub) sub.emplace();
    const std::size_t first = keys_.size();
    (*this)(key, *sub);
    if (!saved) Unset(first, false);  // its keys' values are those it is set with
    sub = saved;
  }
  /// A list of structs: the list itself, then the keys of one item made from the item's
  /// defaults (the list holding that item alone while it is probed).
  template <Visitable T>
  void operator()(const char* key, std::vector<T>& list) {
    Add({Shown(key), "list of maps", std::to_string(list.size()) + (list.size() == 1 ? " item" : " items"), false, {}});
    const std::vector<T> saved = list;
    list.assign(1, T{});
    Enter(std::string(key) + ".0", std::string(key) + "[]");
    list.front().Visit(*this);
    Leave();
    list = saved;
  }

 private:
  explicit Describer(ValidateFn validate) : validate_(std::move(validate)) {}
  std::string Path(const char* key) const;   ///< as Validate names it ("events.0.at_s")
  std::string Shown(const char* key) const;  ///< as the reference shows it ("events[].at_s")
  void Enter(const std::string& path_part, const std::string& shown_part);
  void Leave();
  void Add(KeyDescription key) { keys_.push_back(std::move(key)); }
  /// Keys from `first` on belong to an optional that is unset by default (with no value of
  /// their own when `clear_values`: an optional scalar).
  void Unset(std::size_t first, bool clear_values);
  /// Sets the key to each probe in turn (`set(i)` for i = 0..probes-1), keeping what Validate
  /// says of `path`; `restore` puts its value back.
  void Probe(KeyDescription& key, const std::string& path, int probes, const std::function<void(int)>& set,
             const std::function<void()>& restore);
  template <class V>
  void Number(const char* key, V& value, const char* type, const std::string& text, const std::vector<V>& probes);

  ValidateFn validate_;
  std::vector<std::string> path_, shown_;
  std::vector<KeyDescription> keys_;
};

}  // namespace heli::config
