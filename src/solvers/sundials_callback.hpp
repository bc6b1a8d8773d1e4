#pragma once
// The one exception guard of every SUNDIALS callback (CVODE, ARKODE, KINSOL): C code must not see a
// C++ exception. A model exception is unrecoverable (-1) and its message is kept in `error` for the
// integrator's SolverFailure; `f` itself returns 0, or +1 for a recoverable failure (a non-finite
// value, after which the integrator retries with a smaller step or KINSOL's line search backs off).
#include <exception>
#include <string>

namespace lvsim {

template <class F>
int guardedCallback(std::string& error, const char* what, F&& f) {
  try {
    return f();
  } catch (const std::exception& e) {
    error = std::string(what) + " threw: " + e.what();
  } catch (...) {
    error = std::string(what) + " threw a non-standard exception";
  }
  return -1;
}

}  // namespace lvsim
