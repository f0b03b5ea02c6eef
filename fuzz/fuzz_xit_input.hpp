#pragma once
// How fuzz_xit turns its input into a reader call (shared with the replay of committed inputs in
// tests/geometry/fuzz_regression_test.cpp): the input is the text of an IJK .xit table, parsed by
// read_xit_text (what read_xit does after reading the file) under the name "input.xit".
#include <string>
#include <string_view>

#include "fuzz_support.hpp"
#include "tviv/geometry/table_xit.hpp"

namespace tviv::fuzz {

inline void feed_xit(std::string_view input) { read_xit_text(std::string(input), "input.xit"); }

}  // namespace tviv::fuzz
