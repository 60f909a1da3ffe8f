# cmake --install: the libraries, the public headers (include/snakesim/), the snakesim
# executable, the scenes, and lib/cmake/snakesim/ (config, version and exported targets), so
# that find_package(snakesim CONFIG REQUIRED) gives snakesim::snakesim.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SNAKESIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/snakesim)

# The headers: the public ones of include/snakesim/ (the API: snakesim.hpp, scene, simulation,
# controller, state, result), and the source headers they include, found by following their
# #include "folder/x.hpp" lines, each under include/snakesim/<folder>/ so that the public
# headers' includes resolve in a consumer. Nothing else is installed: the solver's, the
# renderer's, the figures' and the apps' internals stay in the build.
function(snakesim_header_closure out)
  set(todo ${ARGN})
  set(seen "")
  while(todo)
    list(POP_FRONT todo h)
    if(h IN_LIST seen)
      continue()
    endif()
    list(APPEND seen ${h})
    file(STRINGS ${PROJECT_SOURCE_DIR}/${h} incs REGEX "^[ \t]*#[ \t]*include[ \t]*\"[a-z_]+/[A-Za-z0-9_]+\\.hpp\"")
    foreach(line IN LISTS incs)
      string(REGEX REPLACE ".*\"([a-z_]+/[A-Za-z0-9_]+\\.hpp)\".*" "\\1" inc "${line}")
      if(EXISTS ${PROJECT_SOURCE_DIR}/${inc})
        list(APPEND todo ${inc})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
file(GLOB _public_headers RELATIVE ${PROJECT_SOURCE_DIR}/include CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/include/snakesim/*.hpp)
set(_public_sources "")
foreach(h IN LISTS _public_headers)
  install(FILES ${PROJECT_SOURCE_DIR}/include/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/snakesim)
  file(STRINGS ${PROJECT_SOURCE_DIR}/include/${h} incs REGEX "^#include \"[a-z_]+/[A-Za-z0-9_]+\\.hpp\"")
  foreach(line IN LISTS incs)
    string(REGEX REPLACE ".*\"([a-z_]+/[A-Za-z0-9_]+\\.hpp)\".*" "\\1" inc "${line}")
    list(APPEND _public_sources ${inc})
  endforeach()
endforeach()
snakesim_header_closure(SNAKESIM_INSTALLED_HEADERS ${_public_sources})
foreach(h IN LISTS SNAKESIM_INSTALLED_HEADERS)
  get_filename_component(_dir ${h} DIRECTORY)
  install(FILES ${PROJECT_SOURCE_DIR}/${h} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/snakesim/${_dir})
endforeach()
list(LENGTH SNAKESIM_INSTALLED_HEADERS _n)
message(STATUS "snakesim: cmake --install puts the public headers and the ${_n} source headers they include")

install(TARGETS snake_geometry snake_fcl snake_engine snake_io snake_mesh_assimp
                snake_render snake_sim snakesim_sdk
        EXPORT snakesimTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/snakesim ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS snakesim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/assets/scenes ${PROJECT_SOURCE_DIR}/assets/meshes
        DESTINATION ${CMAKE_INSTALL_DATADIR}/snakesim OPTIONAL)
install(EXPORT snakesimTargets NAMESPACE snakesim:: DESTINATION ${SNAKESIM_CMAKE_DIR})

# The config re-finds the dependencies the static libraries link, with the same settings.
set(SNAKESIM_CONFIG_SIMD_OPTIONS "${SNAKESIM_ABI_OPTIONS}")
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/snakesimConfig.cmake.in
  ${PROJECT_BINARY_DIR}/snakesimConfig.cmake INSTALL_DESTINATION ${SNAKESIM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/snakesimConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/snakesimConfig.cmake ${PROJECT_BINARY_DIR}/snakesimConfigVersion.cmake
        DESTINATION ${SNAKESIM_CMAKE_DIR})

# cpack -G DEB (from the build folder): a .deb of this installed tree under /usr (the library,
# headers, CMake config, bin/snakesim, the scenes and the Python module in Debian's
# /usr/lib/python3/dist-packages), depending on the -dev packages the CMake config re-finds.
# tools/test_package.sh tests it as it tests a prefix.
set(CPACK_PACKAGE_NAME snakesim)
set(CPACK_PACKAGE_VENDOR "snakesim")
set(CPACK_PACKAGE_CONTACT "snakesim maintainers <snakesim@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "Non-smooth 3D snake robot simulator (Transeth et al.): library, CLI and Python module")
set(CPACK_PACKAGE_VERSION ${PROJECT_VERSION})
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_PACKAGE_SHLIBDEPS ON)  # the shared libraries bin/snakesim and the module link
set(CPACK_DEBIAN_PACKAGE_DEPENDS
    "libeigen3-dev, libfcl-dev, libccd-dev, libassimp-dev, libpng-dev, libdeflate-dev, \
libosmesa6-dev, nlohmann-json3-dev, pkg-config, python3, python3-numpy")
set(CPACK_GENERATOR DEB)
include(CPack)
