// adrcsm runner: a law chosen by its key with parameters given by field name, as the
// command's flags give them (--law brl --epsilon 30 --a 0.5). Everything here comes from
// the laws' descriptors: a new law gets its flags without a change here.
#pragma once

#include <map>
#include <string>
#include <variant>
#include <vector>

#include "sim/any_controller.hpp"

namespace adrcsm::run {

/// One flag: a field name used by one or more laws, with what it means for each.
struct LawOption {
  std::string name;  ///< e.g. "epsilon"
  std::string help;  ///< e.g. "CRL, PRL, ...: gain, (0, inf)"
};

/// The keys of every law ("crl", ..., "brl"), in AllLaws order.
std::vector<std::string> law_keys();

/// Every field name of every law, once, sorted.
std::vector<LawOption> law_options();

/// The law `key` with its defaults, and each given field set from its text. Returns the
/// law, or the error: a field the law does not have, a value that is not a number or not
/// one of the choices, or one outside its range ("--a = -1 is outside the allowed range
/// (0, inf) for BRL").
std::variant<sim::LawConfig, std::string> law_from_values(
    const std::string& key, const std::map<std::string, std::string>& given);

}  // namespace adrcsm::run
