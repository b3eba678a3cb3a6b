# Install rules (included from the top-level CMakeLists.txt when PTNSB_INSTALL is on):
#   lib/            the static libraries (ptnsb_base ... ptnsb_io, ptnsb_runner, ptnsb_figures,
#                   ptnsb_render)
#   lib/ptnsb/      ptnsb_render.so, the render module the program loads to draw frames
#   include/ptnsb/  the public headers only (internal ones live in src/ and render/)
#   lib/cmake/ptnsb ptnsbConfig.cmake, ptnsbConfigVersion.cmake, ptnsbTargets*.cmake
#   lib/pkgconfig   ptnsb.pc
#   bin/            the ptnsb program (PTNSB_BUILD_APP)
#   share/ptnsb/scenes  the shipped scenes (scenes/*.yaml and liveness/*.yaml; also compiled in)
#   lib/python3/dist-packages/ptnsb  the Python module (PTNSB_BUILD_PYTHON; python/CMakeLists.txt,
#                   PTNSB_PYTHON_INSTALL_DIR)
# Every DESTINATION is relative, so `cmake --install BUILD --prefix DIR` writes under DIR only.
include(CMakePackageConfigHelpers)

set(ptnsb_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/ptnsb)

install(TARGETS ${PTNSB_LIBRARIES} ptnsb_core EXPORT ptnsbTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(PTNSB_HAVE_RENDER OFF)
set(ptnsb_header_excludes "")
if(TARGET ptnsb_render)
  set(PTNSB_HAVE_RENDER ON)
  install(TARGETS ptnsb_figures ptnsb_render EXPORT ptnsbTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
    INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()
  set(ptnsb_header_excludes PATTERN render EXCLUDE)
endif()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/ptnsb DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
  FILES_MATCHING PATTERN "*.hpp" ${ptnsb_header_excludes})

install(EXPORT ptnsbTargets NAMESPACE ptnsb:: DESTINATION ${ptnsb_cmake_dir})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/ptnsbConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ptnsbConfig.cmake INSTALL_DESTINATION ${ptnsb_cmake_dir})
# 0.x: a minor release may change the API (SemVer's rule before 1.0), so a request for 0.1 accepts
# 0.1.z only. SameMajorVersion would let find_package(ptnsb 0.1) take an incompatible 0.2.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ptnsbConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/ptnsbConfig.cmake ${PROJECT_BINARY_DIR}/ptnsbConfigVersion.cmake
  DESTINATION ${ptnsb_cmake_dir})

# ptnsb.pc, relocatable: prefix is found from the .pc file's own directory.
string(REGEX REPLACE "[^/]+" ".." ptnsb_pc_up "${CMAKE_INSTALL_LIBDIR}/pkgconfig")
configure_file(${PROJECT_SOURCE_DIR}/cmake/ptnsb.pc.in ${PROJECT_BINARY_DIR}/ptnsb.pc @ONLY)
install(FILES ${PROJECT_BINARY_DIR}/ptnsb.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

if(TARGET ptnsb)
  install(TARGETS ptnsb RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
# Where the program looks for it (render/render_loader.cpp): <bindir>/../<libdir>/ptnsb.
if(TARGET ptnsb_render_module)
  install(TARGETS ptnsb_render_module LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/ptnsb)
endif()
# With the data files beside them (scenes/*.csv: a leader's recorded path), so that the copies
# run as files too.
file(GLOB ptnsb_shipped_scenes ${PROJECT_SOURCE_DIR}/scenes/*.yaml ${PROJECT_SOURCE_DIR}/scenes/*.csv)
install(FILES ${ptnsb_shipped_scenes} DESTINATION ${CMAKE_INSTALL_DATADIR}/ptnsb/scenes)
file(GLOB ptnsb_shipped_liveness_scenes ${PROJECT_SOURCE_DIR}/scenes/liveness/*.yaml)
install(FILES ${ptnsb_shipped_liveness_scenes}
  DESTINATION ${CMAKE_INSTALL_DATADIR}/ptnsb/scenes/liveness)
install(FILES ${PROJECT_SOURCE_DIR}/LICENSE ${PROJECT_SOURCE_DIR}/CITATION.cff
  DESTINATION ${CMAKE_INSTALL_DOCDIR})
