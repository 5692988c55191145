# The installed package: the headers, the built-in models, the license, the CMake package
# (find_package(diffkin), components core and io) and the pkg-config files (diffkin-core,
# diffkin). Nothing in it names the prefix it was installed to, so the prefix may move:
# the CMake files and the pkg-config files find it from where they lie.
include(CMakePackageConfigHelpers)
set(DIFFKIN_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/diffkin)

install(DIRECTORY include/diffkin DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ../LICENSE DESTINATION ${CMAKE_INSTALL_DOCDIR})
install(TARGETS diffkin_core EXPORT diffkinCoreTargets)
install(EXPORT diffkinCoreTargets NAMESPACE diffkin:: DESTINATION ${DIFFKIN_CMAKE_DIR})
if(DIFFKIN_IO)
  install(DIRECTORY ../models/ DESTINATION ${CMAKE_INSTALL_DATADIR}/diffkin/models FILES_MATCHING PATTERN "*.json")
  install(TARGETS diffkin_io diffkin EXPORT diffkinTargets)
  install(EXPORT diffkinTargets NAMESPACE diffkin:: DESTINATION ${DIFFKIN_CMAKE_DIR})
endif()
configure_package_config_file(cmake/diffkinConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/diffkinConfig.cmake
  INSTALL_DESTINATION ${DIFFKIN_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/diffkinConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/diffkinConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/diffkinConfigVersion.cmake
        DESTINATION ${DIFFKIN_CMAKE_DIR})

# pkg-config: the prefix as a path from the .pc file's own folder (${pcfiledir}), which
# pkg-config and pkgconf both know.
set(DIFFKIN_PKGCONFIG_DIR ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
file(RELATIVE_PATH DIFFKIN_PC_TO_PREFIX /prefix/${DIFFKIN_PKGCONFIG_DIR} /prefix)
string(REGEX REPLACE "/$" "" DIFFKIN_PC_TO_PREFIX "${DIFFKIN_PC_TO_PREFIX}")
foreach(dir INCLUDEDIR DATADIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(DIFFKIN_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(DIFFKIN_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
set(pc_files diffkin-core)
if(DIFFKIN_IO)
  list(APPEND pc_files diffkin)
endif()
foreach(pc ${pc_files})
  configure_file(cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${DIFFKIN_PKGCONFIG_DIR})
endforeach()
