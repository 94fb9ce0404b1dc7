#pragma once
// `heli-hil config-reference`: every configuration key a user can set (scenario, scene, camera,
// plant, vision, control, campaign), generated from the parameters' own declarations: each
// key's path and type from its struct's Visit, its default from the parameter files, the values
// it accepts from its Validate (core/config_describe.h), its unit from its name's suffix, its
// meaning from the comment beside it in the parameter file that sets it. docs/configuration.md
// is its output; a test fails when the two differ.
#include <map>
#include <string>

namespace heli::app {

/// A block-style YAML file's comments by key path (dotted, a block list's items as "key[]",
/// each under `prefix`): the comment after the key on its line (and the comment lines lined up
/// under it), else the comment lines right above it.
std::map<std::string, std::string> YamlKeyComments(const std::string& text, const std::string& prefix = "");

/// The unit a key's name says (STYLE.md: SI units carry no suffix, every other unit one):
/// "m" for `_m`, "deg/s" for `_deg_s`; "" when it has no unit suffix.
std::string UnitOfKey(const std::string& key);

/// The reference as Markdown, from the data files in `data_dir`.
std::string ConfigReferenceMarkdown(const std::string& data_dir);

/// Prints it; returns 0.
int ConfigReferenceCommand();

}  // namespace heli::app
