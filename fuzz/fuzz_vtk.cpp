// libFuzzer target: read_dataset on a .vtk file.
#include "fuzz_dataset.hpp"

TVIV_FUZZ_DATASET(".vtk")
