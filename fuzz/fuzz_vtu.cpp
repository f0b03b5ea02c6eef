// libFuzzer target: read_dataset on a .vtu file.
#include "fuzz_dataset.hpp"

TVIV_FUZZ_DATASET(".vtu")
