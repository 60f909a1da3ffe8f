# The Python module (python/): pybind11 + Python 3 with NumPy, all from Debian
# (pybind11-dev, python3-dev, python3-numpy). Missing any of them skips the module with a
# message; it never fails the configure.
#
# snakesim_find_python(): sets SNAKESIM_PYTHON_ENABLED; call before the libraries are created
# (the module links the static libraries into a shared object, so they are built with -fPIC).
# snakesim_add_python_module(): the module target, its install rule and its pytest entry.

macro(snakesim_find_python)
  set(SNAKESIM_PYTHON_ENABLED OFF)
  if(SNAKESIM_BUILD_PYTHON)
    # python3 on PATH may be a separate build without NumPy (README.md, "Python"):
    # prefer Debian's interpreter, which has the python3-* packages.
    if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
      set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the module")
    endif()
    find_package(Python3 COMPONENTS Interpreter Development.Module NumPy QUIET)
    if(Python3_FOUND)
      find_package(pybind11 CONFIG QUIET)
    endif()
    if(NOT Python3_FOUND)
      message(STATUS "snakesim: Python module skipped: no Python 3 with development files and "
                     "NumPy (apt-get install python3-dev python3-numpy; or -DPython3_EXECUTABLE=...)")
    elseif(NOT pybind11_FOUND)
      message(STATUS "snakesim: Python module skipped: pybind11 not found (apt-get install pybind11-dev)")
    else()
      set(SNAKESIM_PYTHON_ENABLED ON)
      message(STATUS "snakesim: Python module for ${Python3_EXECUTABLE} (${Python3_VERSION}, "
                     "NumPy ${Python3_NumPy_VERSION}, pybind11 ${pybind11_VERSION})")
      # -fno-semantic-interposition: with -fPIC alone GCC stops inlining our global functions
      # (they could be interposed in a shared library), which changes where it contracts a*b+c
      # into an FMA and so the trajectory bytes; with it the code is the non-PIC code.
      set(CMAKE_POSITION_INDEPENDENT_CODE ON)
      add_compile_options(-fno-semantic-interposition)
    endif()
  endif()
endmacro()

function(snakesim_add_python_module)
  pybind11_add_module(snakesim_python MODULE python/snakesim_module.cpp python/module_common.cpp
                      python/render.cpp python/run_folder.cpp)
  set_target_properties(snakesim_python PROPERTIES
    OUTPUT_NAME snakesim
    LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
  target_link_libraries(snakesim_python PRIVATE snakesim_sdk)
  target_compile_options(snakesim_python PRIVATE ${SNAKESIM_WARNINGS})
  target_compile_definitions(snakesim_python PRIVATE SNAKESIM_VERSION="${PROJECT_VERSION}")
  set(SNAKESIM_PYTHON_INSTALL_DIR
      "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages"
      CACHE STRING "Where cmake --install puts the Python module, relative to the prefix")
  # Into a prefix: lib/python3.X/site-packages (PYTHONPATH=P/...). Into /usr (the .deb that
  # cpack -G DEB makes, whose install prefix is /usr): Debian's lib/python3/dist-packages, where
  # /usr/bin/python3 finds it without PYTHONPATH. Chosen when installing, not when configuring.
  install(CODE "
    if(CMAKE_INSTALL_PREFIX STREQUAL \"/usr\")
      set(_snakesim_py lib/python3/dist-packages)
    else()
      set(_snakesim_py \"${SNAKESIM_PYTHON_INSTALL_DIR}\")
    endif()
    file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/\${_snakesim_py}\" TYPE MODULE
         FILES \"$<TARGET_FILE:snakesim_python>\")")
  if(SNAKESIM_BUILD_TESTS)
    # pytest exit code 5 (no tests collected) fails the test like any other non-zero code.
    add_test(NAME python.pytest
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python.pytest PROPERTIES
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SNAKESIM_EXE=$<TARGET_FILE:snakesim>;SNAKESIM_ASSETS=${PROJECT_SOURCE_DIR}/assets"
      TIMEOUT 600)
  endif()
endfunction()
