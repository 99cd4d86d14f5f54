# Installs the libraries, headers and the CMake package (find_package(Tandem)):
#   <prefix>/lib/libtandem_{core,states,model}.a, <prefix>/include/tandem/...,
#   <prefix>/lib/cmake/Tandem/{TandemConfig,TandemConfigVersion,TandemTargets,TandemPlugin}.cmake
# A user's plugin project then builds with find_package(Tandem) and tandem_add_plugin().
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
include(${CMAKE_CURRENT_LIST_DIR}/TandemPlugin.cmake)
include(${CMAKE_CURRENT_LIST_DIR}/TandemBehavior.cmake)

set(TANDEM_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/Tandem)
set(TANDEM_INSTALLED_COMPONENTS)
set(tandem_install_targets)
foreach(component core states model)
  if(TARGET tandem_${component})
    set_target_properties(tandem_${component} PROPERTIES EXPORT_NAME ${component})
    set_property(TARGET tandem_${component} APPEND PROPERTY INTERFACE_COMPILE_FEATURES cxx_std_20)
    list(APPEND tandem_install_targets tandem_${component})
    list(APPEND TANDEM_INSTALLED_COMPONENTS ${component})
  endif()
endforeach()

# The libraries are static: a user of Tandem::states or Tandem::model links their private
# dependencies too, so the package finds them again (pkg-config modules by their module name).
set(tandem_dependencies)
foreach(target IN LISTS tandem_install_targets)
  get_target_property(links ${target} LINK_LIBRARIES)
  foreach(link IN LISTS links)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" link "${link}")
    if(link MATCHES "^PkgConfig::(.+)$")
      set(prefix ${CMAKE_MATCH_1})
      if(NOT DEFINED ${prefix}_MODULE_NAME)
        message(FATAL_ERROR "install.cmake: ${target} links ${link}, but the pkg-config module behind it is unknown")
      endif()
      list(APPEND tandem_dependencies
        "if(NOT TARGET ${link})\n  find_dependency(PkgConfig)\n  pkg_check_modules(${prefix} REQUIRED QUIET IMPORTED_TARGET ${${prefix}_MODULE_NAME})\nendif()")
    elseif(link STREQUAL "nlohmann_json::nlohmann_json")
      list(APPEND tandem_dependencies "find_dependency(nlohmann_json ${nlohmann_json_VERSION})")
    elseif(link STREQUAL "yaml-cpp" OR link STREQUAL "yaml-cpp::yaml-cpp")
      list(APPEND tandem_dependencies "find_dependency(yaml-cpp)")
    elseif(link MATCHES "^Threads::")
      list(APPEND tandem_dependencies "find_dependency(Threads)")
    elseif(link MATCHES "^Boost::")
      list(APPEND tandem_dependencies "find_dependency(Boost)")
    elseif(link MATCHES "^([A-Za-z0-9_]+)::" AND NOT link MATCHES "^Tandem::")
      list(APPEND tandem_dependencies "find_dependency(${CMAKE_MATCH_1})")
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES tandem_dependencies)
list(JOIN tandem_dependencies "\n" TANDEM_CONFIG_DEPENDENCIES)

install(TARGETS ${tandem_install_targets}
  EXPORT TandemTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/tandem
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp")
install(EXPORT TandemTargets
  NAMESPACE Tandem::
  FILE TandemTargets.cmake
  DESTINATION ${TANDEM_INSTALL_CMAKEDIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/TandemConfig.cmake.in
  ${PROJECT_BINARY_DIR}/TandemConfig.cmake
  INSTALL_DESTINATION ${TANDEM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/TandemConfigVersion.cmake
  VERSION ${PROJECT_VERSION}
  COMPATIBILITY SameMinorVersion)
install(FILES
  ${PROJECT_BINARY_DIR}/TandemConfig.cmake
  ${PROJECT_BINARY_DIR}/TandemConfigVersion.cmake
  ${CMAKE_CURRENT_LIST_DIR}/TandemPlugin.cmake
  ${CMAKE_CURRENT_LIST_DIR}/TandemBehavior.cmake
  DESTINATION ${TANDEM_INSTALL_CMAKEDIR})
