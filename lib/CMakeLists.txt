# The portable core: C11, fixed-point only, freestanding headers, no heap, no static mutable state.
file(GLOB RATTLE_LIB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
add_library(rattle STATIC ${RATTLE_LIB_SOURCES})
add_library(rattle::rattle ALIAS rattle)
target_include_directories(rattle PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_options(rattle PRIVATE -ffreestanding -fno-builtin -fstack-usage)
rattle_warnings(rattle)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS rattle EXPORT rattleTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/rattle DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT rattleTargets NAMESPACE rattle:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rattle)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/rattleConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/rattleConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rattle)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/rattleConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/rattleConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/rattleConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/rattle)
