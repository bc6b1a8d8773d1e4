#pragma once
// Input and output errors: one line naming the file, the key or object (and line where known) and
// what is wrong; and the one exit-code table of every lvsim subcommand (README, "Exit codes").
#include <exception>
#include <stdexcept>
#include <string>

namespace lvsim {

class InputError : public std::runtime_error {
 public:
  // line <= 0: unknown. Message: "FILE:LINE: KEY: WHAT" (parts that are unknown are left out).
  InputError(const std::string& file, const std::string& key, long line, const std::string& what);
};

// A failure while writing. Message: "FILE: OBJECT: WHAT" (OBJECT left out when it is the file).
class OutputError : public std::runtime_error {
 public:
  OutputError(const std::string& file, const std::string& object, const std::string& what);
};

// Control characters are escaped (\xHH): the message is one line whatever the input held.
std::string formatInputError(const std::string& file, const std::string& key, long line,
                             const std::string& what);

// Exit codes of every subcommand.
enum ExitCode : int {
  kExitOk = 0,
  kExitTolerance = 1,  // lvsim compare: --tol exceeded
  kExitInput = 2,      // bad input or usage
  kExitSolver = 3,     // the solver failed or the run diverged (partial results kept and marked)
  kExitIo = 4,         // an output could not be written (disk full, permissions, non-regular target)
};

// The exit code of an exception that ends a subcommand: OutputError -> kExitIo, everything else
// (InputError, std::invalid_argument / domain_error from the model's input checks) -> kExitInput.
int exitCodeOf(const std::exception& e);

}  // namespace lvsim
