// The adrcsm command's first word, before CLI11 parses (command_word.hpp).
#include "command_word.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "scenario/error.hpp"
#include "scenario/reader.hpp"

namespace adrcsm::cli {

std::optional<int> command_word(CLI::App& app, int argc, char** argv) {
  std::vector<std::string> names;
  for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
  const std::string list = scenario::join(names);
  int at = 1;
  while (at < argc && argv[at][0] == '-') {
    const std::string flag = argv[at];
    if (flag == "-h" || flag == "--help" || flag == "--version") return std::nullopt;
    ++at;
  }
  if (at == argc) {
    std::fprintf(stderr,
                 "adrcsm: a command is required: %s (adrcsm help COMMAND for its options)\n",
                 list.c_str());
    return 2;
  }
  const std::string word = argv[at];
  if (word == "help") {
    if (at + 1 == argc) {
      std::cout << app.help();
      return 0;
    }
    const std::string topic = argv[at + 1];
    if (std::find(names.begin(), names.end(), topic) != names.end()) {
      try {
        app.parse(topic + " --help", false);  // as `adrcsm COMMAND --help` prints it
      } catch (const CLI::ParseError& e) {
        return app.exit(e);
      }
      return 0;
    }
    const std::string near = scenario::Reader::suggest(topic, names);
    std::fprintf(stderr, "adrcsm help: no command '%s'%s; commands: %s\n",
                 scenario::one_line(topic).c_str(),
                 near.empty() ? "" : (" (did you mean '" + near + "'?)").c_str(), list.c_str());
    return 2;
  }
  if (std::find(names.begin(), names.end(), word) != names.end()) return std::nullopt;
  const std::string near = scenario::Reader::suggest(word, names);
  std::fprintf(stderr,
               "adrcsm: no command '%s'%s; commands: %s (adrcsm help COMMAND for its "
               "options)\n",
               scenario::one_line(word).c_str(),
               near.empty() ? "" : (" (did you mean '" + near + "'?)").c_str(), list.c_str());
  return 2;
}

}  // namespace adrcsm::cli
