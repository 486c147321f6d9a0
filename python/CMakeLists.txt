# The Python module: `import sailtraj` (pybind11, numpy arrays in and out). Built for Debian's
# /usr/bin/python3 (where python3-numpy, -pytest and -distributed live) unless
# Python_EXECUTABLE says otherwise. Importable from the build tree (build/python) and installed
# under PREFIX/lib/python3/dist-packages.
if(NOT Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 CONFIG REQUIRED)

file(GLOB py_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
# NO_EXTRAS: no link-time optimisation (the bindings are thin; the work is in the static
# libraries, which are not LTO objects) and no strip: the serial LTO link took 44 s of the
# build (D88).
pybind11_add_module(_sailtraj NO_EXTRAS ${py_srcs})
target_link_libraries(_sailtraj PRIVATE sailtraj_scenarios)
sailtraj_warnings(_sailtraj)
set(py_out ${PROJECT_BINARY_DIR}/python/sailtraj)
set_target_properties(_sailtraj PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${py_out})
# The pure-Python part of the package, copied beside the extension at build time: sailtraj/*.py
# and the sailtraj.study package (sailtraj/study/*.py).
file(GLOB py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sailtraj/*.py)
file(GLOB py_study_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/sailtraj/study/*.py)
add_custom_target(sailtraj_python_files ALL
  COMMAND ${CMAKE_COMMAND} -E make_directory ${py_out}/study
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py_files} ${py_out}
  COMMAND ${CMAKE_COMMAND} -E copy_if_different ${py_study_files} ${py_out}/study
  DEPENDS ${py_files} ${py_study_files})
add_dependencies(_sailtraj sailtraj_python_files)

if(SAILTRAJ_INSTALL)
  set(SAILTRAJ_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
      "Where the sailtraj Python package is installed, relative to the prefix")
  install(TARGETS _sailtraj LIBRARY DESTINATION ${SAILTRAJ_PYTHON_INSTALL_DIR}/sailtraj)
  install(FILES ${py_files} DESTINATION ${SAILTRAJ_PYTHON_INSTALL_DIR}/sailtraj)
  install(FILES ${py_study_files} DESTINATION ${SAILTRAJ_PYTHON_INSTALL_DIR}/sailtraj/study)
endif()

if(SAILTRAJ_BUILD_TESTS)
  # The pytest suite, as one ctest test per file so that ctest's closing line counts them.
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(stem ${t} NAME_WE)
    add_test(NAME python.${stem}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set_tests_properties(python.${stem} PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SAILTRAJ_BIN=${PROJECT_BINARY_DIR}/sailtraj;SAILTRAJ_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
      TIMEOUT 900)
  endforeach()
endif()
