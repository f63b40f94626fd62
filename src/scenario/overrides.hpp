// adrcsm scenario files: reading a file into a TOML table and applying --set overrides.
#pragma once

#include <toml++/toml.h>

#include <string>

namespace adrcsm::scenario {

/// Parses a scenario file; throws ScenarioError "FILE:LINE: what" or "FILE: cannot read".
toml::table parse(const std::string& path);
/// The text of a scenario file; throws ScenarioError "FILE: cannot read: why".
std::string read_text(const std::string& path);
/// Parses `text` as the file `path` (errors and sources name it); throws ScenarioError
/// "FILE:LINE: what".
toml::table parse_text(const std::string& text, const std::string& path);

/// Applies one "KEY=VALUE" override to root (a controller is named by its name,
/// controller.BRL.law.epsilon=50, or by its index as errors name it, controller[0].c1=5). Every
/// node it creates carries the argument as its source, so an error in it names the argument. Throws
/// ScenarioError. Returns the key it set, a controller named by its index (controller[0].c1
/// for controller.BRL.c1 when BRL is the first): two overrides of one key return the same.
std::string apply_override(toml::table& root, const std::string& arg);

/// The text between the two --set arguments of an error for one key set twice:
/// "--set B: KEY is set already by --set A".
inline constexpr const char* kSetAlready = " is set already by --set ";

}  // namespace adrcsm::scenario
