#include "core/config_describe.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <limits>

namespace heli::config {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Values no parameter is meant to take: every bound a Validate checks fails for one of them.
const std::vector<double> kNumberProbes = {kNaN, -1e300, -1.0, 0.0, 1e300};
const std::vector<int> kIntegerProbes = {-1000000000, -1, 0, 1000000000};
const char* const kNameProbe = "\x01not-a-name";

// A message that quotes the probe itself (a 1e300 written out): it says what that value does,
// not what the key accepts.
bool QuotesAProbe(const std::string& message) {
  int digits = 0;
  for (const char c : message) {
    digits = std::isdigit(static_cast<unsigned char>(c)) ? digits + 1 : 0;
    if (digits >= 12) return true;
  }
  return message.find("nan") != std::string::npos || message.find("\x01") != std::string::npos;
}

std::string Join(const std::vector<std::string>& parts) {
  std::string out;
  for (const std::string& p : parts) out.append(out.empty() ? "" : ".").append(p);
  return out;
}

std::string Text(const std::vector<double>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out.append(i ? ", " : "").append(ExactText(v[i]));
  return out + "]";
}

std::string Text(const std::vector<std::string>& v) {
  std::string out = "[";
  for (size_t i = 0; i < v.size(); ++i) out.append(i ? ", " : "").append(v[i]);
  return out + "]";
}

}  // namespace

std::string Describer::Path(const char* key) const {
  std::vector<std::string> parts = path_;
  parts.emplace_back(key);
  return Join(parts);
}

std::string Describer::Shown(const char* key) const {
  std::vector<std::string> parts = shown_;
  parts.emplace_back(key);
  return Join(parts);
}

void Describer::Enter(const std::string& path_part, const std::string& shown_part) {
  path_.push_back(path_part);
  shown_.push_back(shown_part);
}

void Describer::Leave() {
  path_.pop_back();
  shown_.pop_back();
}

void Describer::Unset(std::size_t first, bool clear_values) {
  for (std::size_t i = first; i < keys_.size(); ++i) {
    keys_[i].optional = true;
    if (clear_values) keys_[i].value.clear();
  }
}

void Describer::Probe(KeyDescription& key, const std::string& path, int probes, const std::function<void(int)>& set,
                      const std::function<void()>& restore) {
  const std::string prefix = path + ": ";
  for (int i = 0; i < probes; ++i) {
    set(i);
    for (const std::string& problem : validate_()) {
      if (problem.rfind(prefix, 0) != 0) continue;
      const std::string said = problem.substr(prefix.size());
      if (QuotesAProbe(said)) continue;
      if (std::find(key.accepted.begin(), key.accepted.end(), said) == key.accepted.end()) key.accepted.push_back(said);
    }
  }
  restore();
}

template <class V>
void Describer::Number(const char* key, V& value, const char* type, const std::string& text, const std::vector<V>& probes) {
  KeyDescription k{Shown(key), type, text, false, {}};
  const V saved = value;
  Probe(k, Path(key), static_cast<int>(probes.size()), [&](int i) { value = probes[static_cast<size_t>(i)]; },
        [&] { value = saved; });
  Add(std::move(k));
}

void Describer::operator()(const char* key, double& value) { Number(key, value, "number", ExactText(value), kNumberProbes); }

void Describer::operator()(const char* key, int& value) {
  Number(key, value, "integer", std::to_string(value), kIntegerProbes);
}

void Describer::operator()(const char* key, std::int64_t& value) {
  Number<std::int64_t>(key, value, "integer", std::to_string(value), {-1, 0});
}

void Describer::operator()(const char* key, std::uint64_t& value) {
  Number<std::uint64_t>(key, value, "integer", std::to_string(value), {0});
}

void Describer::operator()(const char* key, bool& value) { Add({Shown(key), "flag", value ? "true" : "false", false, {}}); }

void Describer::operator()(const char* key, std::string& value) {
  KeyDescription k{Shown(key), "name", value, false, {}};
  const std::string saved = value;
  Probe(k, Path(key), 1, [&](int) { value = kNameProbe; }, [&] { value = saved; });
  Add(std::move(k));
}

void Describer::operator()(const char* key, Eigen::Vector3d& value) {
  KeyDescription k{Shown(key), "[x, y, z]", Text({value.x(), value.y(), value.z()}), false, {}};
  const Eigen::Vector3d saved = value;
  Probe(k, Path(key), static_cast<int>(kNumberProbes.size()),
        [&](int i) { value.setConstant(kNumberProbes[static_cast<size_t>(i)]); }, [&] { value = saved; });
  Add(std::move(k));
}

void Describer::operator()(const char* key, Eigen::Vector2d& value) {
  KeyDescription k{Shown(key), "[x, y]", Text({value.x(), value.y()}), false, {}};
  const Eigen::Vector2d saved = value;
  Probe(k, Path(key), static_cast<int>(kNumberProbes.size()),
        [&](int i) { value.setConstant(kNumberProbes[static_cast<size_t>(i)]); }, [&] { value = saved; });
  Add(std::move(k));
}

void Describer::operator()(const char* key, std::vector<double>& value) {
  KeyDescription k{Shown(key), "numbers", Text(value), false, {}};
  const std::vector<double> saved = value;
  // Empty, then as long as it is with every element at each number probe.
  Probe(k, Path(key), 1 + static_cast<int>(kNumberProbes.size()),
        [&](int i) {
          if (i == 0) value.clear();
          else value.assign(std::max<size_t>(saved.size(), 1), kNumberProbes[static_cast<size_t>(i - 1)]);
        },
        [&] { value = saved; });
  Add(std::move(k));
}

void Describer::operator()(const char* key, std::vector<std::string>& value) {
  KeyDescription k{Shown(key), "names", Text(value), false, {}};
  const std::vector<std::string> saved = value;
  Probe(k, Path(key), 1, [&](int) { value.assign(std::max<size_t>(saved.size(), 1), kNameProbe); },
        [&] { value = saved; });
  Add(std::move(k));
}

void Describer::operator()(const char* key, std::optional<double>& value) {
  const std::optional<double> saved = value;
  value = value.value_or(0.0);
  const std::size_t first = keys_.size();
  (*this)(key, *value);
  if (!saved) Unset(first, true);
  value = saved;
}

}  // namespace heli::config
