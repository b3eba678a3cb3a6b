# Minimal tests/CMakeLists.txt of the render branch; reconciled with the core's at merge.
find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(render)
