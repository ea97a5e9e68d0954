# The Python module `revisit` (pybind11): the package src/python/revisit/ with the binding
# _revisit, assembled in ${PROJECT_BINARY_DIR}/python (PYTHONPATH=build/python) and installed
# by `cmake --install` into ${REVISIT_PYTHON_DIR}.
#
# Debian's Python by default: python3-pybind11, -shapely and -matplotlib are installed for it
# (another python3 first on PATH, e.g. pyenv's, would not see them).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3.9 COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 2.6 CONFIG REQUIRED)

pybind11_add_module(_revisit module.cpp)
target_link_libraries(_revisit PRIVATE revisit_api)
target_compile_options(_revisit PRIVATE -Wall -Wextra)
set(package_dir ${PROJECT_BINARY_DIR}/python/revisit)
set_target_properties(_revisit PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir})
set(package_files __init__.py campaigns.py _revisit.pyi py.typed)
foreach(f IN LISTS package_files)
  configure_file(revisit/${f} ${package_dir}/${f} COPYONLY)
endforeach()

set(REVISIT_PYTHON_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the package revisit, relative to the prefix")
install(TARGETS _revisit LIBRARY DESTINATION ${REVISIT_PYTHON_DIR}/revisit)
list(TRANSFORM package_files PREPEND revisit/)
install(FILES ${package_files} DESTINATION ${REVISIT_PYTHON_DIR}/revisit)

# The interpreter the tests run the module with (tests/python).
set(REVISIT_PYTHON ${Python_EXECUTABLE} PARENT_SCOPE)
