# A project that includes ptnsb's sources with add_subdirectory (tests/package/add_subdirectory
# .cmake configures it with CLI11, GoogleTest and RapidCheck disabled, so it fails if ptnsb asks for
# them, and with an empty CMAKE_BUILD_TYPE, which ptnsb must leave alone).
cmake_minimum_required(VERSION 3.25)
project(ptnsb_subdirectory_consumer LANGUAGES CXX)

set(build_type_before "${CMAKE_BUILD_TYPE}")
if(NOT PTNSB_BINARY_DIR)
  set(PTNSB_BINARY_DIR ${CMAKE_BINARY_DIR}/ptnsb)
endif()
add_subdirectory(${PTNSB_SOURCE_DIR} ${PTNSB_BINARY_DIR})
if(NOT "${CMAKE_BUILD_TYPE}" STREQUAL "${build_type_before}")
  message(FATAL_ERROR "ptnsb changed the parent's CMAKE_BUILD_TYPE to '${CMAKE_BUILD_TYPE}'")
endif()
foreach(target ptnsb ptnsb_tests ptnsb_scale_bench)
  if(TARGET ${target})
    message(FATAL_ERROR "ptnsb under add_subdirectory defined '${target}' (app/tests/bench on)")
  endif()
endforeach()
if(NOT TARGET ptnsb::ptnsb OR NOT TARGET ptnsb::render)
  message(FATAL_ERROR "ptnsb under add_subdirectory lacks ptnsb::ptnsb or ptnsb::render")
endif()

add_executable(own_world ${PTNSB_EXAMPLE})
target_link_libraries(own_world PRIVATE ptnsb::ptnsb)
