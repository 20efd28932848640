#pragma once
// The message of the error a call must raise: one helper for every "bad input" test.

#include <catch2/catch.hpp>
#include <string>

namespace vigil::test {

// what() of the exception of type E that f() throws; fails the test when f() throws none.
template <typename E, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  FAIL("no error was raised");
  return {};
}

}  // namespace vigil::test
