// libFuzzer target: open_series on a .csv collection (steps a.vti, b.vti beside it).
#include "fuzz_series.hpp"

TVIV_FUZZ_SERIES(".csv")
