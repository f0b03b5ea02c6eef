// libFuzzer target: read_dataset on a .vts file.
#include "fuzz_dataset.hpp"

TVIV_FUZZ_DATASET(".vts")
