// adrcsm runner: what a library entry point tells its caller. The command turns an Outcome into
// its exit code and its lines on stdout and stderr; Python and MEX into a value or an error.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace adrcsm::run {

struct Outcome {
  enum class Status {
    kOk,        ///< done: output holds the answer
    kFailed,    ///< the input was good but the work or an output failed
    kBadInput,  ///< the input was refused: message says why, nothing was done
  };
  Status status = Status::kOk;
  std::string message;                ///< why, where not kOk: one line, no command name
  bool message_names_file = false;    ///< message starts FILE:LINE: (a scenario's error)
  std::vector<std::string> warnings;  ///< what the caller should be told beside the answer
  std::string output;                 ///< the answer: text, or one JSON object and a newline

  [[nodiscard]] bool ok() const { return status == Status::kOk; }
  /// The command's exit code: 0 done, 1 failed, 2 bad input.
  [[nodiscard]] int exit_code() const {
    return status == Status::kOk ? 0 : status == Status::kFailed ? 1 : 2;
  }
  [[nodiscard]] static Outcome bad_input(std::string why, bool names_file = false) {
    Outcome o;
    o.status = Status::kBadInput;
    o.message = std::move(why);
    o.message_names_file = names_file;
    return o;
  }
};

}  // namespace adrcsm::run
