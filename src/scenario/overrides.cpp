#include "overrides.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "reader.hpp"

namespace adrcsm::scenario {
namespace {

// The characters of the number that starts at pos (line and column from 1, columns in code
// points, as toml++ counts them), "" when pos is not in text.
std::string number_at(std::string_view text, const toml::source_position& pos) {
  std::size_t i = 0;
  for (toml::source_index line = 1; line < pos.line; ++line) {
    i = text.find('\n', i);
    if (i == std::string_view::npos) return "";
    ++i;
  }
  // A byte order mark at the start is no column.
  if (pos.line == 1 && text.starts_with("\xEF\xBB\xBF")) i = 3;
  for (toml::source_index col = 1; col < pos.column && i < text.size(); ++col) {
    ++i;
    while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) ++i;
  }
  std::size_t end = i;
  while (end < text.size() &&
         std::string_view("0123456789+-._eE").find(text[end]) != std::string_view::npos)
    ++end;
  return std::string(text.substr(i, end - i));
}

// A decimal that is not 0 but reads as 0: toml++ takes 1e-400 as 0 without a word. The first
// float under node (tables in key order) that did, by its own text (found by its source
// position in `text`): its key path (prefix, then .KEY and [N]), its text and position;
// false when there is none.
bool find_underflow(const toml::node& node, std::string_view text, const std::string& path,
                    std::string& key, std::string& number, toml::source_position& at) {
  if (const auto* f = node.as_floating_point()) {
    if (f->get() != 0.0) return false;
    const std::string n = number_at(text, node.source().begin);
    if (range_problem(n).empty()) return false;
    key = path;
    number = n;
    at = node.source().begin;
    return true;
  }
  if (const auto* a = node.as_array()) {
    for (std::size_t i = 0; i < a->size(); ++i)
      if (find_underflow((*a)[i], text, path + "[" + std::to_string(i) + "]", key, number, at))
        return true;
    return false;
  }
  if (const auto* t = node.as_table()) {
    for (const auto& [k, v] : *t)
      if (find_underflow(v, text,
                         path.empty() ? std::string(k.str()) : path + "." + std::string(k.str()),
                         key, number, at))
        return true;
  }
  return false;
}

}  // namespace

std::string apply_override(toml::table& root, const std::string& arg) {
  const auto eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError("--set " + arg + ": expected KEY=VALUE, e.g. simulation.duration=5");
  const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
  std::vector<std::string> parts;
  for (std::size_t start = 0;;) {
    const auto dot = key.find('.', start);
    parts.push_back(key.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  // Every node and key the override creates carries the --set argument as its source, so
  // that an error in it names the argument (a copied toml node loses its source; a moved
  // one keeps it).
  const std::string source = "--set " + arg;
  const toml::table source_holder = toml::parse("v = {}", source);
  const toml::source_region src = source_holder.get("v")->source();
  toml::table* t = &root;
  std::string target;  // the key, controllers named by index
  auto extend = [&](const std::string& part) { target += (target.empty() ? "" : ".") + part; };
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    // NAME[N]: the table N of the array NAME, as errors name it (controller[0].c1).
    if (const auto open = parts[i].find('['); open != std::string::npos && open > 0 &&
                                              parts[i].back() == ']' &&
                                              open + 2 < parts[i].size()) {
      const std::string name = parts[i].substr(0, open),
                        digits = parts[i].substr(open + 1, parts[i].size() - open - 2);
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
      if (ec != std::errc() || end != digits.data() + digits.size())
        throw ScenarioError(
            "--set " + arg + ": " + parts[i] + ": expected NAME[N] with N a non-negative integer",
            {key});
      toml::array* arr = t->get_as<toml::array>(name);
      if (!arr || arr->empty())
        throw ScenarioError(
            "--set " + arg + ": " + parts[i] + ": " + name + " is not an array of tables here",
            {key});
      toml::table* element = index < arr->size() ? (*arr)[index].as_table() : nullptr;
      if (!element)
        throw ScenarioError("--set " + arg + ": " + parts[i] + ": there are " + name + "[0] to " +
                                name + "[" + std::to_string(arr->size() - 1) + "]",
                            {key});
      t = element;
      extend(name + "[" + std::to_string(index) + "]");
      continue;
    }
    if (parts[i] == "controller") {
      toml::array* arr = t->get_as<toml::array>("controller");
      if (!arr || i + 2 >= parts.size())
        throw ScenarioError("--set " + arg + ": expected controller.NAME.KEY=VALUE");
      toml::table* found = nullptr;
      std::size_t found_index = 0;
      std::vector<std::string> names;
      for (std::size_t k = 0; k < arr->size(); ++k) {
        toml::table* ct = (*arr)[k].as_table();
        if (!ct) continue;
        const auto n = ct->get_as<std::string>("name");
        if (n) names.push_back(n->get());
        if (n && n->get() == parts[i + 1]) {
          found = ct;
          found_index = k;
        }
      }
      if (!found)
        throw ScenarioError("--set " + arg + ": no controller named \"" + parts[i + 1] +
                                "\"; the scenario has: " + join(names),
                            {key});
      t = found;
      extend("controller[" + std::to_string(found_index) + "]");
      ++i;
      continue;
    }
    toml::node* n = t->get(parts[i]);
    if (!n) {
      toml::table created = toml::parse("v = {}", source);
      t->insert(toml::key(parts[i], src), std::move(*created.get("v")));
      n = t->get(parts[i]);
    }
    if (!n->is_table())
      throw ScenarioError("--set " + arg + ": " + parts[i] + " is not a table", {key});
    t = n->as_table();
    extend(parts[i]);
  }
  extend(parts.back());
  // The value as TOML (numbers, inf, arrays, quoted strings), else as a bare string.
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, source);
  } catch (const toml::parse_error&) {
    // A number TOML cannot hold (1e400, an integer past 64 bits) is not a string.
    static const std::regex number(R"(^[+-]?[0-9][0-9_]*(\.[0-9_]+)?([eE][+-]?[0-9_]+)?$)");
    if (std::regex_match(value, number))
      throw ScenarioError("--set " + arg + ": " + key + ": " + value +
                          " is out of range; allowed: a number of magnitude at most "
                          "1.7976931348623157e+308 (an integer: within +-9223372036854775807)");
    // Any other text is a bare string, quotes and backslashes included.
    parsed = toml::parse("v = \"\"", source);
    parsed.get_as<std::string>("v")->get() = value;
  }
  std::string where, number;
  toml::source_position at;
  if (find_underflow(*parsed.get("v"), "v = " + value, key, where, number, at))
    throw ScenarioError("--set " + arg + ": " + where + ": " + number + range_problem(number));
  t->insert_or_assign(toml::key(parts.back(), src), std::move(*parsed.get("v")));
  return target;
}

std::string read_text(const std::string& path) {
  // A directory, a device (/dev/zero never ends) or a pipe is no scenario file.
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!ec && std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw ScenarioError(one_line(path + ": cannot read: not a regular file"));
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ScenarioError(one_line(path + ": cannot read: " + std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ScenarioError(one_line(path + ": cannot read: " + std::strerror(errno)));
  return text.str();
}

toml::table parse_text(const std::string& text, const std::string& path) {
  toml::table root;
  try {
    root = toml::parse(text, path);
  } catch (const toml::parse_error& e) {
    throw ScenarioError(one_line(path + ":" + std::to_string(e.source().begin.line) + ": " +
                                 std::string(e.description())));
  }
  std::string key, number;
  toml::source_position at;
  if (find_underflow(root, text, "", key, number, at))
    throw ScenarioError(one_line(path + ":" + std::to_string(at.line) + ": " + key + ": " + number +
                                 range_problem(number)));
  return root;
}

toml::table parse(const std::string& path) { return parse_text(read_text(path), path); }

}  // namespace adrcsm::scenario
