# `cmake --install build --prefix P`: the libraries (static), their public headers and the tviv
# program under P, and the CMake package P/lib/cmake/tviv (tvivConfig.cmake, its version file,
# the exported targets tviv::core, tviv::geometry, tviv::validate, tviv::render, and
# FindTetGen.cmake). A consumer: find_package(tviv REQUIRED) and link tviv::geometry etc., or
# find_package(tviv REQUIRED COMPONENTS core) to need only what tviv::core needs;
# examples/consumer is one, and scripts/test-install.sh builds it against an installed tree.
include(CMakePackageConfigHelpers)

set(TVIV_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/tviv)

install(TARGETS tviv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# One targets file per stage (tviv_<stage>Targets.cmake); tvivConfig.cmake loads those of the
# components asked for and of the stages they link.
foreach(stage core geometry render validate)
  install(EXPORT tviv_${stage}Targets NAMESPACE tviv:: DESTINATION ${TVIV_INSTALL_CMAKEDIR})
endforeach()

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/tvivConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/tvivConfig.cmake
  INSTALL_DESTINATION ${TVIV_INSTALL_CMAKEDIR})
# 0.x: a minor version may change the API, so only the same major.minor is compatible.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/tvivConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/tvivConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/tvivConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/FindTetGen.cmake
        DESTINATION ${TVIV_INSTALL_CMAKEDIR})
