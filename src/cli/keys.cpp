// adrcsm keys: the scenario key tables, the fuzz dictionary, and a Markdown file's
// generated tables rewritten in place (keys.hpp).
#include "keys.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <stdexcept>
#include <system_error>

#include "report/output_dir.hpp"
#include "scenario/schema_docs.hpp"

namespace adrcsm::cli {
namespace {

// FILE with its generated tables rewritten (schema_update): the new text goes to a file
// beside it, with FILE's permissions, which then replaces FILE, so FILE is whole either way.
void update_tables(const std::string& file) {
  if (file.empty()) throw std::invalid_argument("--update needs the file to rewrite");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw std::invalid_argument(file + ": cannot read it");
  const std::string doc{std::istreambuf_iterator<char>(in), {}};
  const std::string now = scenario::schema_update(doc);
  if (now == doc) return;
  const std::filesystem::path tmp = file + ".update-tmp";
  {
    report::OutputFile f(tmp);  // removes what it wrote when a write fails
    f.stream() << now;
    f.commit();
  }
  try {
    std::filesystem::permissions(tmp, std::filesystem::status(file).permissions());
    std::filesystem::rename(tmp, file);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
  std::cout << "keys: updated the key tables of " << file << "\n";
}

}  // namespace

int keys(const std::string* section, bool dictionary, const std::string* update) {
  try {
    if (update) {
      if (section) throw std::invalid_argument("--update takes no section");
      if (dictionary) throw std::invalid_argument("choose one: --update or --dictionary");
      update_tables(*update);
      return 0;
    }
    if (dictionary) {
      if (section) throw std::invalid_argument("--dictionary takes no section");
      std::cout << scenario::schema_dictionary();
      return 0;
    }
    if (section) {
      std::cout << scenario::schema_markdown(*section);
      return 0;
    }
    std::string all;
    for (const auto& s : scenario::schema_sections())
      all += (all.empty() ? "### " : "\n### ") + s + "\n\n" + scenario::schema_markdown(s);
    std::cout << all;
    return 0;
  } catch (const std::invalid_argument& e) {  // bad input
    std::fprintf(stderr, "keys: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {  // an output that failed
    std::fprintf(stderr, "keys: %s\n", e.what());
    return 1;
  }
}

}  // namespace adrcsm::cli
