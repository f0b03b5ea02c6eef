// libFuzzer target: read_dataset on a .nrrd file.
#include "fuzz_dataset.hpp"

TVIV_FUZZ_DATASET(".nrrd")
