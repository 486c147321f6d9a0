# Finds the SuiteSparse pieces sailtraj uses (UMFPACK, CHOLMOD, SPQR and their dependencies).
# Debian's SuiteSparse 5.12 ships no CMake config, so they are located directly. Defines the
# imported target SailtrajSuiteSparse::SuiteSparse. Used by the build and, installed beside
# sailtrajConfig.cmake, by consumers of the installed package.
include(FindPackageHandleStandardArgs)
find_path(SailtrajSuiteSparse_INCLUDE_DIR umfpack.h PATH_SUFFIXES suitesparse)
set(_sailtraj_ss_libs umfpack cholmod spqr suitesparseconfig amd colamd)
set(_sailtraj_ss_vars SailtrajSuiteSparse_INCLUDE_DIR)
foreach(lib ${_sailtraj_ss_libs})
  find_library(SailtrajSuiteSparse_${lib}_LIBRARY ${lib})
  list(APPEND _sailtraj_ss_vars SailtrajSuiteSparse_${lib}_LIBRARY)
endforeach()
find_package_handle_standard_args(SailtrajSuiteSparse REQUIRED_VARS ${_sailtraj_ss_vars})
if(SailtrajSuiteSparse_FOUND AND NOT TARGET SailtrajSuiteSparse::SuiteSparse)
  add_library(SailtrajSuiteSparse::SuiteSparse INTERFACE IMPORTED)
  set_target_properties(SailtrajSuiteSparse::SuiteSparse PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${SailtrajSuiteSparse_INCLUDE_DIR}")
  foreach(lib ${_sailtraj_ss_libs})
    set_property(TARGET SailtrajSuiteSparse::SuiteSparse APPEND PROPERTY
      INTERFACE_LINK_LIBRARIES "${SailtrajSuiteSparse_${lib}_LIBRARY}")
  endforeach()
endif()
