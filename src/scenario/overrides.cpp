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

#include "nesting.hpp"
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
// float under root (tables in key order) that did, by its own text (found by its source
// position in `text`): its key path (prefix, then .KEY and [N]), its text and position;
// false when there is none. The walk keeps its own stack and one path, each part appended
// and removed in turn: no recursion and no copy of the path per level.
bool find_underflow(const toml::node& root, std::string_view text, const std::string& prefix,
                    std::string& key, std::string& number, toml::source_position& at) {
  struct Frame {
    const toml::node* node;
    std::size_t path_size;  // the path's length at this node
    std::size_t next = 0;   // the next element of an array
    toml::table::const_iterator entry{};
    bool started = false;
  };
  std::string path = prefix;
  std::vector<Frame> stack{{&root, path.size()}};
  while (!stack.empty()) {
    Frame& f = stack.back();
    path.resize(f.path_size);
    const toml::node* child = nullptr;
    if (const auto* fp = f.node->as_floating_point()) {
      if (fp->get() == 0.0) {
        const std::string n = number_at(text, f.node->source().begin);
        if (!range_problem(n).empty()) {
          key = path;
          number = n;
          at = f.node->source().begin;
          return true;
        }
      }
    } else if (const auto* a = f.node->as_array()) {
      if (f.next < a->size()) {
        path += '[';
        path += std::to_string(f.next);
        path += ']';
        child = &(*a)[f.next++];
      }
    } else if (const auto* t = f.node->as_table()) {
      if (!f.started) {
        f.entry = t->cbegin();
        f.started = true;
      }
      if (f.entry != t->cend()) {
        if (!path.empty()) path += '.';
        path += f.entry->first.str();
        child = &f.entry->second;
        ++f.entry;
      }
    }
    if (child)
      stack.push_back({child, path.size()});
    else
      stack.pop_back();
  }
  return false;
}

// One part of a --set key: its text (unquoted) and whether it was quoted ("a.b" is one
// part, and a quoted "c[0]" names no array element).
struct KeyPart {
  std::string text;
  bool quoted = false;
};

// The index of the first c in s at or after `from` and outside quotes, npos if none.
std::size_t find_unquoted(const std::string& s, char c, std::size_t from = 0) {
  char quote = 0;
  for (std::size_t i = from; i < s.size(); ++i) {
    if (quote) {
      if (quote == '"' && s[i] == '\\')
        ++i;
      else if (s[i] == quote)
        quote = 0;
    } else if (s[i] == '"' || s[i] == '\'') {
      quote = s[i];
    } else if (s[i] == c) {
      return i;
    }
  }
  return std::string::npos;
}

// The dotted parts of a --set key as TOML reads a dotted key: bare parts trimmed of spaces,
// "basic" parts with their escapes, 'literal' parts as written. `arg` names the argument in
// errors. More than kMaxNesting parts is an error, found before the rest is read.
std::vector<KeyPart> key_parts(const std::string& key, const std::string& arg) {
  std::vector<KeyPart> parts;
  for (std::size_t start = 0;;) {
    if (parts.size() == kMaxNesting)
      throw ScenarioError(
          one_line("--set " + arg + ": the key has more than " + std::to_string(kMaxNesting) +
                   " dotted parts; allowed: at most " + std::to_string(kMaxNesting)));
    const std::size_t dot = find_unquoted(key, '.', start);
    const std::size_t end = dot == std::string::npos ? key.size() : dot;
    std::size_t first = start, last = end;
    while (first < last && (key[first] == ' ' || key[first] == '\t')) ++first;
    while (last > first && (key[last - 1] == ' ' || key[last - 1] == '\t')) --last;
    KeyPart part;
    const std::string text = key.substr(first, last - first);
    if (!text.empty() && (text[0] == '"' || text[0] == '\'')) {
      // One string, ending where it ends: no multi-line string (TOML keys cannot be one), no
      // text after it.
      if (text.starts_with("\"\"\"") || text.starts_with("\'\'\'") || text.size() < 2 ||
          text.back() != text[0])
        throw ScenarioError(
            one_line("--set " + arg + ": " + text + ": expected a key part or one quoted string"));
      try {
        part.text = toml::parse("k = " + text).get_as<std::string>("k")->get();
      } catch (const toml::parse_error&) {
        throw ScenarioError(
            one_line("--set " + arg + ": " + text + ": expected a key part or one quoted string"));
      }
      part.quoted = true;
    } else {
      part.text = text;
    }
    parts.push_back(std::move(part));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// The table N of the array NAME that a part NAME[N] names (as errors name it:
// controller[0].c1), with its name in `name_out`; none where the part is not of that form.
toml::table* array_element(toml::table& t, const KeyPart& kp, const std::string& source,
                           const std::string& key, std::string& name_out) {
  const std::string& part = kp.text;
  const auto open = part.find('[');
  if (kp.quoted || open == std::string::npos || open == 0 || part.back() != ']' ||
      open + 2 >= part.size())
    return nullptr;
  const std::string name = part.substr(0, open),
                    digits = part.substr(open + 1, part.size() - open - 2);
  std::size_t index = 0;
  const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (ec != std::errc() || end != digits.data() + digits.size())
    throw ScenarioError(
        one_line(source + ": " + part + ": expected NAME[N] with N a non-negative integer"), {key});
  toml::array* arr = t.get_as<toml::array>(name);
  if (!arr || arr->empty())
    throw ScenarioError(
        one_line(source + ": " + part + ": " + name + " is not an array of tables here"), {key});
  toml::table* element = index < arr->size() ? (*arr)[index].as_table() : nullptr;
  if (!element)
    throw ScenarioError(one_line(source + ": " + part + ": there are " + name + "[0] to " + name +
                                 "[" + std::to_string(arr->size() - 1) + "]"),
                        {key});
  name_out = name + "[" + std::to_string(index) + "]";
  return element;
}

// The [[controller]] table named `wanted`, with its index; the names there are in the error
// where none has it.
toml::table& named_controller(toml::array& arr, const std::string& wanted,
                              const std::string& source, const std::string& key,
                              std::size_t& index) {
  toml::table* found = nullptr;
  std::vector<std::string> names;
  for (std::size_t k = 0; k < arr.size(); ++k) {
    toml::table* ct = arr[k].as_table();
    if (!ct) continue;
    const auto n = ct->get_as<std::string>("name");
    if (n) names.push_back(n->get());
    if (n && n->get() == wanted) {
      found = ct;
      index = k;
    }
  }
  if (!found)
    throw ScenarioError(one_line(source + ": no controller named \"" + wanted +
                                 "\"; the scenario has: " + join(names)),
                        {key});
  return *found;
}

// The value of a --set as TOML (numbers, inf, arrays, quoted strings), else as a bare string;
// a table holding it as "v".
toml::table parse_value(const std::string& value, const std::string& source,
                        const std::string& key) {
  toml::table parsed;
  try {
    parsed = toml::parse("v = " + value, source);
  } catch (const toml::parse_error&) {
    // A number TOML cannot hold (1e400, an integer past 64 bits) is not a string.
    static const std::regex number(R"(^[+-]?[0-9][0-9_]*(\.[0-9_]+)?([eE][+-]?[0-9_]+)?$)");
    if (std::regex_match(value, number))
      throw ScenarioError(one_line(source + ": " + key + ": " + value +
                                   " is out of range; allowed: a number of magnitude at most "
                                   "1.7976931348623157e+308 (an integer: within "
                                   "+-9223372036854775807)"));
    // Any other text is a bare string, quotes and backslashes included.
    parsed = toml::parse("v = \"\"", source);
    parsed.get_as<std::string>("v")->get() = value;
  }
  std::string where, number;
  toml::source_position at;
  if (find_underflow(*parsed.get("v"), "v = " + value, key, where, number, at))
    throw ScenarioError(one_line(source + ": " + where + ": " + number + range_problem(number)));
  return parsed;
}

}  // namespace

std::string apply_override(toml::table& root, const std::string& arg) {
  const auto eq = find_unquoted(arg, '=');
  if (eq == std::string::npos || eq == 0)
    throw ScenarioError(
        one_line("--set " + arg + ": expected KEY=VALUE, e.g. simulation.duration=5"));
  const std::string key = arg.substr(0, eq), value = arg.substr(eq + 1);
  const std::vector<KeyPart> parts = key_parts(key, arg);
  const std::string source = "--set " + arg;
  if (nesting_problem("v = " + value, parts.size() - 1))
    throw ScenarioError(one_line(nesting_message(source)));
  // Every node and key the override creates carries the --set argument as its source, so
  // that an error in it names the argument (a copied toml node loses its source; a moved
  // one keeps it). One parse makes them all, so they share one copy of the argument's text:
  // t0 .. tN, a table for each part that may have to be created.
  std::string tables;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    tables += 't';
    tables += std::to_string(i);
    tables += " = {}\n";
  }
  toml::table created = toml::parse(tables, source);
  const toml::source_region src = created.get("t0")->source();
  toml::table* t = &root;
  std::string target;  // the key, controllers named by index
  auto extend = [&](const std::string& part) { target += (target.empty() ? "" : ".") + part; };
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    const std::string& part = parts[i].text;
    std::string element_name;
    if (toml::table* element = array_element(*t, parts[i], source, key, element_name)) {
      t = element;
      extend(element_name);
      continue;
    }
    if (part == "controller") {
      toml::array* arr = t->get_as<toml::array>("controller");
      if (!arr || i + 2 >= parts.size())
        throw ScenarioError(one_line(source + ": expected controller.NAME.KEY=VALUE"));
      std::size_t index = 0;
      t = &named_controller(*arr, parts[i + 1].text, source, key, index);
      extend("controller[" + std::to_string(index) + "]");
      ++i;
      continue;
    }
    toml::node* n = t->get(part);
    if (!n) {
      toml::node& fresh = *created.get(std::string(1, 't') += std::to_string(i));
      t->insert(toml::key(part, src), std::move(fresh));
      n = t->get(part);
    }
    if (!n->is_table())
      throw ScenarioError(one_line(source + ": " + part + " is not a table"), {key});
    t = n->as_table();
    extend(part);
  }
  extend(parts.back().text);
  toml::table parsed = parse_value(value, source, key);
  t->insert_or_assign(toml::key(parts.back().text, src), std::move(*parsed.get("v")));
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
  // toml++ parses and frees nested tables recursively: a deep file must be refused first.
  if (const auto p = nesting_problem(text))
    throw ScenarioError(one_line(nesting_message(path + ":" + std::to_string(p->line))));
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
