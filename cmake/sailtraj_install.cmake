# cmake --install BUILD --prefix P: the layer libraries, their public headers under
# P/include/sailtraj/<layer>/ (internal/ folders and the CLI's headers stay out), the sailtraj
# CLI in P/bin, and the CMake package sailtraj::sailtraj in P/lib/cmake/sailtraj.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(_targets sailtraj_lib sailtraj_solver sailtraj_mesh sailtraj_scenarios sailtraj_sailtraj)
set_target_properties(sailtraj_lib PROPERTIES EXPORT_NAME lib)
set_target_properties(sailtraj_solver PROPERTIES EXPORT_NAME solver)
set_target_properties(sailtraj_mesh PROPERTIES EXPORT_NAME mesh)
set_target_properties(sailtraj_scenarios PROPERTIES EXPORT_NAME scenarios)
install(TARGETS ${_targets} EXPORT sailtrajTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
if(TARGET sailtraj_app)
  install(TARGETS sailtraj_app RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
foreach(layer lib solver mesh scenarios)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${layer}/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sailtraj/${layer}
          FILES_MATCHING PATTERN "*.h"
          PATTERN "internal" EXCLUDE
          PATTERN "cli" EXCLUDE)
endforeach()

set(_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/sailtraj)
install(EXPORT sailtrajTargets NAMESPACE sailtraj:: DESTINATION ${_cmakedir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/sailtrajConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/sailtrajConfig.cmake
                              INSTALL_DESTINATION ${_cmakedir})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/sailtrajConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/sailtrajConfig.cmake
              ${PROJECT_BINARY_DIR}/sailtrajConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSailtrajSuiteSparse.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSailtrajIpopt.cmake
              ${PROJECT_SOURCE_DIR}/cmake/FindSailtrajErfa.cmake
        DESTINATION ${_cmakedir})
install(FILES ${PROJECT_SOURCE_DIR}/data/soyuz_heo_performance.csv
        DESTINATION ${CMAKE_INSTALL_DATADIR}/sailtraj)
