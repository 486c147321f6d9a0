# Finds ERFA (Debian liberfa-dev, the "Essential Routines for Fundamental Astronomy", a
# re-licensed SOFA) through pkg-config, else by find_path/find_library: Debian's ERFA 2.0 ships
# no CMake config. Defines the imported target SailtrajErfa::erfa. Used by the build
# (lib/ephemeris.cc, privately) and, installed beside sailtrajConfig.cmake, by consumers: the
# static sailtraj::lib names it as a link-only dependency.
include(FindPackageHandleStandardArgs)
find_package(PkgConfig QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(SAILTRAJ_ERFA_PC QUIET erfa)
endif()
find_path(SAILTRAJ_ERFA_INCLUDE_DIR erfa.h HINTS ${SAILTRAJ_ERFA_PC_INCLUDE_DIRS})
find_library(SAILTRAJ_ERFA_LIBRARY NAMES erfa HINTS ${SAILTRAJ_ERFA_PC_LIBRARY_DIRS})
find_package_handle_standard_args(SailtrajErfa
                                  REQUIRED_VARS SAILTRAJ_ERFA_LIBRARY SAILTRAJ_ERFA_INCLUDE_DIR
                                  VERSION_VAR SAILTRAJ_ERFA_PC_VERSION)
if(SailtrajErfa_FOUND AND NOT TARGET SailtrajErfa::erfa)
  add_library(SailtrajErfa::erfa UNKNOWN IMPORTED)
  set_target_properties(SailtrajErfa::erfa PROPERTIES
    IMPORTED_LOCATION ${SAILTRAJ_ERFA_LIBRARY}
    INTERFACE_INCLUDE_DIRECTORIES ${SAILTRAJ_ERFA_INCLUDE_DIR})
endif()
