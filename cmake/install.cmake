# Install rules: the public headers, libjawsim, the jawsim command, the CMake
# package (find_package(jawsim) -> jawsim::jawsim) and jawsim.pc. Both the
# package and the .pc file locate the prefix from where they are installed,
# so `cmake --install build --prefix DIR` works for any DIR.
include(CMakePackageConfigHelpers)
set(JAW_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/jawsim)

# jawsim.pc serves both kinds: `pkg-config --libs jawsim` for the shared
# library, `pkg-config --static --libs jawsim` adds what a static one needs.
# Bullet and FCL enter by their libraries (Libs.private), not by name
# (Requires.private), so that their compile flags (Bullet's define and include
# dir, FCL's -std=c++11 and Eigen paths) never reach a consumer.
set(JAW_PC_REQUIRES_PRIVATE "assimp yaml-0.1 libcjson ccd nlopt")
set(JAW_PC_LIBS_PRIVATE "")
foreach(dir ${BULLET_LIBRARY_DIRS} ${FCL_LIBRARY_DIRS})
  if(NOT dir IN_LIST CMAKE_C_IMPLICIT_LINK_DIRECTORIES)
    string(APPEND JAW_PC_LIBS_PRIVATE " -L${dir}")
  endif()
endforeach()
# meshoptimizer has no .pc file: it enters by its library too.
set(JAW_PC_LIBS ${BULLET_LIBRARIES} ${FCL_LIBRARIES} meshoptimizer ${JAW_CXX_RUNTIME} m)
list(REMOVE_DUPLICATES JAW_PC_LIBS)
list(TRANSFORM JAW_PC_LIBS PREPEND "-l")
list(JOIN JAW_PC_LIBS " " JAW_PC_LIBS)
string(STRIP "${JAW_PC_LIBS_PRIVATE} ${JAW_PC_LIBS} ${CMAKE_THREAD_LIBS_INIT}" JAW_PC_LIBS_PRIVATE)
# The same modules, for the CMake package of a static library.
set(JAW_PACKAGE_MODULES "bullet-float64 fcl ${JAW_PC_REQUIRES_PRIVATE}")
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(JAW_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
else()
  file(RELATIVE_PATH JAW_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
  string(REGEX REPLACE "/$" "" JAW_PC_TO_PREFIX "${JAW_PC_TO_PREFIX}")
  set(JAW_PC_PREFIX "\${pcfiledir}/${JAW_PC_TO_PREFIX}")
endif()
foreach(dir LIBDIR INCLUDEDIR)
  if(IS_ABSOLUTE "${CMAKE_INSTALL_${dir}}")
    set(JAW_PC_${dir} "${CMAKE_INSTALL_${dir}}")
  else()
    set(JAW_PC_${dir} "\${prefix}/${CMAKE_INSTALL_${dir}}")
  endif()
endforeach()
configure_file(cmake/jawsim.pc.in jawsim.pc @ONLY)

# 0.x: a minor version may change the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/jawsimConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)

# Everything of one library kind, in the layout a build of that kind installs.
# The imported target's file is named after the kind. ARGN: extra install()
# options (a component).
function(jaw_install_kind target kind)
  string(TOLOWER ${kind} kind)
  install(TARGETS ${target} EXPORT jawsim_${kind}
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} ${ARGN}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ${ARGN})
  install(DIRECTORY include/jawsim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} ${ARGN}
    FILES_MATCHING PATTERN "*.h")
  install(EXPORT jawsim_${kind} NAMESPACE jawsim:: FILE jawsim-${kind}-targets.cmake
    DESTINATION ${JAW_CMAKE_DIR} ${ARGN})
  set(JAW_PACKAGE_KIND ${kind})
  configure_package_config_file(cmake/jawsimConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/${kind}/jawsimConfig.cmake INSTALL_DESTINATION ${JAW_CMAKE_DIR})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${kind}/jawsimConfig.cmake
    ${CMAKE_CURRENT_BINARY_DIR}/jawsimConfigVersion.cmake DESTINATION ${JAW_CMAKE_DIR} ${ARGN})
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/jawsim.pc
    DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig ${ARGN})
endfunction()

jaw_install_kind(jawsim ${JAW_KIND})
install(TARGETS jawsim_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(JAW_KIND STREQUAL "SHARED" AND NOT IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  file(RELATIVE_PATH JAW_BIN_TO_LIB "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
  set_target_properties(jawsim_cli PROPERTIES INSTALL_RPATH "$ORIGIN/${JAW_BIN_TO_LIB}")
endif()

# The other kind, when built, installs only with `cmake --install BUILD
# --prefix DIR --component static|shared` (into a prefix of its own: it has
# the same file names). The install test uses it to check both kinds.
if(TARGET ${JAW_OTHER_LIB})
  string(TOLOWER ${JAW_OTHER_KIND} JAW_OTHER_COMPONENT)
  jaw_install_kind(${JAW_OTHER_LIB} ${JAW_OTHER_KIND} COMPONENT ${JAW_OTHER_COMPONENT}
    EXCLUDE_FROM_ALL)
endif()
