// libFuzzer target: read_dataset on a .vti file.
#include "fuzz_dataset.hpp"

TVIV_FUZZ_DATASET(".vti")
