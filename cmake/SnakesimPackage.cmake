# cmake --install: the libraries, the public headers under include/snakesim/, the snakesim
# executable, the scenes, and lib/cmake/snakesim/ (config, version and exported targets), so
# that find_package(snakesim CONFIG REQUIRED) gives snakesim::snakesim.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(SNAKESIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/snakesim)

# Headers keep their folder (engine/, geometry/, io/, render/, sim/) under include/snakesim/,
# so the sources' #include "engine/state.hpp" works unchanged in a consumer.
foreach(dir engine geometry io render sim)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/snakesim/${dir}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${PROJECT_SOURCE_DIR}/sim/snakesim.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/snakesim)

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
