# The Python module `mdvae` (build/python/mdvae*.so): pybind11 bindings of the library's
# Denoise, body model and metrics (docs/ARCHITECTURE.md "python"), and its pytest suite.

# Debian's python3-numpy, python3-pytest and pybind11-dev serve /usr/bin/python3; a python3
# earlier in PATH (pyenv, a venv) may lack numpy. -DPython3_EXECUTABLE=... picks another.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
set(PYBIND11_FINDPYTHON ON)  # pybind11 takes the interpreter found above
find_package(pybind11 2.6 CONFIG QUIET)
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "mdvae: the Python module needs python3-dev, python3-numpy and pybind11-dev "
                      "(bash scripts/install-deps.sh installs them), or configure with -DMDVAE_BUILD_PYTHON=OFF")
endif()

file(GLOB MDVAE_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
# NO_EXTRAS: no LTO (the static libraries it links are not LTO objects; LTO of the bindings
# alone buys nothing and costs minutes) and no stripping.
pybind11_add_module(mdvae_python MODULE NO_EXTRAS ${MDVAE_PYTHON_SOURCES})
set_target_properties(mdvae_python PROPERTIES OUTPUT_NAME mdvae
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
# OpenBLAS first among the module's needed libraries, as for every program
# (cmake/MdvaeTargets.cmake): in a Python process LibTorch's BLAS calls then bind to it.
target_link_libraries(mdvae_python PRIVATE ${MDVAE_BLAS_FIRST} mdvae_lib)
# No shared PCH: pybind11's flags (-fvisibility=hidden, Python's includes) differ from the
# libraries', and the bindings are one merged translation unit anyway.
mdvae_apply_defaults(mdvae_python NO_PCH)
if(MDVAE_UNITY_BUILD)
  set_target_properties(mdvae_python PROPERTIES UNITY_BUILD_BATCH_SIZE 0)  # one unit
endif()

if(MDVAE_BUILD_TESTS)
  # python/tests against the built module; MDVAE_BINARY is the CLI the results are compared to;
  # pytest's closing line goes to MDVAE_PYTEST_SUMMARY too (scripts/test.sh prints it).
  add_test(NAME python.pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python.pytest PROPERTIES
    ENVIRONMENT "PYTHONPATH=$<TARGET_FILE_DIR:mdvae_python>;MDVAE_BINARY=$<TARGET_FILE:mdvae>;MDVAE_PYTEST_SUMMARY=${PROJECT_BINARY_DIR}/python/pytest-summary.txt")
endif()
