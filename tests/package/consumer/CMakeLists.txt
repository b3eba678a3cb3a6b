# A project that uses an installed ptnsb (tests/package/install_and_consume.cmake configures it
# with CMAKE_PREFIX_PATH at a temporary install prefix). PTNSB_EXAMPLE: docs/examples/own_world.cpp,
# compiled unchanged.
cmake_minimum_required(VERSION 3.25)
project(ptnsb_consumer LANGUAGES CXX)

find_package(ptnsb 0.1 REQUIRED)
message(STATUS "ptnsb ${ptnsb_VERSION} from ${ptnsb_DIR}")

add_executable(own_world ${PTNSB_EXAMPLE})
target_link_libraries(own_world PRIVATE ptnsb::ptnsb)

# Every installed header compiles on its own include path: an installed header that includes a
# header that was not installed (an internal one, or one left out) fails here.
get_target_property(ptnsb_include_dirs ptnsb::base INTERFACE_INCLUDE_DIRECTORIES)
list(GET ptnsb_include_dirs 0 ptnsb_include_dir)
file(GLOB_RECURSE installed_headers RELATIVE ${ptnsb_include_dir} ${ptnsb_include_dir}/ptnsb/*.hpp)
set(all_headers_cpp "")
foreach(header IN LISTS installed_headers)
  string(APPEND all_headers_cpp "#include \"${header}\"\n")
endforeach()
string(APPEND all_headers_cpp "int main() { return 0; }\n")
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${all_headers_cpp}")
add_executable(all_headers ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
target_link_libraries(all_headers PRIVATE ptnsb::ptnsb)
if(TARGET ptnsb::render)
  target_link_libraries(all_headers PRIVATE ptnsb::render)
  add_executable(render_check render_check.cpp)
  target_link_libraries(render_check PRIVATE ptnsb::render)
elseif(ptnsb_HAVE_RENDER)
  message(FATAL_ERROR "ptnsb was built with the renderer but ptnsb::render is missing")
endif()
