tviv_library(tviv_core
  PUBLIC TBB::tbb nlohmann_json::nlohmann_json Threads::Threads
  PRIVATE pugixml::pugixml ZLIB::ZLIB TetGen::TetGen)
