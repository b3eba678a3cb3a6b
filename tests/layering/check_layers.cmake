# The layering rule, checked on every include of the project's own sources (run by ctest as
# `layering`; `cmake -DSOURCE_DIR=... -P check_layers.cmake` by hand). Each layer may include
# itself and the layers listed for it, and only the third-party headers listed for it; anything
# else fails with the file, the line and the rule it breaks. The layer table of
# docs/architecture.md (its ```layers block) must say the same as the allowed_* lists below: a
# layer missing on either side, or listed with other layers, fails too.
#
#   base <- geometry <- model <- safety <- controller <- sim <- plant (Box2D)
#   model <- scene (yaml-cpp);  sim <- checks <- io (nlohmann_json);  sim <- render (OpenGL)
#   plant, io <- runner (a recorded run: `ptnsb run` and the Python module)
#   runner, scene, render <- workflow (run folders and sweeps: what the program and Python
#   share; of render only the parts without OpenGL: figures, options, the module's loader)
#   everything <- app; everything but render and app <- python (the module's bindings)
#
# Public headers are include/ptnsb/<layer>/*.hpp, included as "ptnsb/<layer>/x.hpp", and are the
# only headers installed. Internal headers live next to their sources (src/<layer>/, render/) and
# are included as "<layer>/x.hpp" (through the private include directory src/) or by file name from
# their own folder; the same layer rule applies to them. A public header may include only public
# headers: one that includes an internal header would not compile once installed.

set(allowed_base "base")
set(allowed_geometry "base;geometry")
set(allowed_model "base;geometry;model")
set(allowed_controller "base;geometry;model;safety;controller")
set(allowed_safety "base;geometry;model;safety")
set(allowed_sim "base;geometry;model;controller;safety;sim")
set(allowed_plant "base;geometry;model;controller;safety;sim;plant")
set(allowed_scene "base;geometry;model;scene")
set(allowed_checks "base;geometry;model;controller;safety;sim;checks")
set(allowed_io "base;geometry;model;controller;safety;sim;checks;io")
set(allowed_runner "base;geometry;model;controller;safety;sim;plant;checks;io;runner")
set(allowed_render "base;geometry;model;sim;render")
set(allowed_workflow
  "base;geometry;model;controller;safety;sim;plant;scene;checks;io;runner;render;workflow")
set(allowed_app
  "base;geometry;model;controller;safety;sim;plant;scene;checks;io;runner;workflow;render;app")
set(allowed_python
  "base;geometry;model;controller;safety;sim;plant;scene;checks;io;runner;workflow;render")

# Third-party headers that belong to one layer: box2d to the plant, yaml-cpp to the scene
# loader, muparser to the model's formulas, OpenGL/OSMesa/stb to the renderer.
set(thirdparty_box2d "plant")
set(thirdparty_yaml-cpp "scene")
set(thirdparty_muParser.h "model")
set(thirdparty_Random123 "base")
set(thirdparty_GL "render")
set(thirdparty_stb_image_write.h "render")
set(thirdparty_stb_easy_font.h "render")

cmake_minimum_required(VERSION 3.25)

if(NOT SOURCE_DIR)
  message(FATAL_ERROR "check_layers.cmake: pass -DSOURCE_DIR=<repository>")
endif()

file(GLOB_RECURSE files RELATIVE ${SOURCE_DIR}
  ${SOURCE_DIR}/include/ptnsb/*.hpp ${SOURCE_DIR}/src/*.cpp ${SOURCE_DIR}/src/*.hpp
  ${SOURCE_DIR}/render/*.cpp ${SOURCE_DIR}/render/*.hpp
  ${SOURCE_DIR}/python/src/*.cpp ${SOURCE_DIR}/python/src/*.hpp)

set(violations 0)
set(checked 0)
foreach(file IN LISTS files)
  if(file MATCHES "^include/ptnsb/([a-z_]+)/")
    set(layer ${CMAKE_MATCH_1})
  elseif(file MATCHES "^src/([a-z_]+)/")
    set(layer ${CMAKE_MATCH_1})
  elseif(file MATCHES "^render/")
    set(layer render)
  elseif(file MATCHES "^python/src/")
    set(layer python)
  else()
    continue()
  endif()
  if(NOT DEFINED allowed_${layer})
    message(SEND_ERROR "${file}: layer '${layer}' has no rule in check_layers.cmake")
    math(EXPR violations "${violations} + 1")
    continue()
  endif()
  file(STRINGS ${SOURCE_DIR}/${file} lines)
  set(number 0)
  foreach(line IN LISTS lines)
    math(EXPR number "${number} + 1")
    if(NOT line MATCHES "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"]")
      continue()
    endif()
    set(header ${CMAKE_MATCH_1})
    math(EXPR checked "${checked} + 1")
    if(file MATCHES "^include/" AND line MATCHES "\"" AND
       NOT (header MATCHES "^ptnsb/" AND EXISTS ${SOURCE_DIR}/include/${header}))
      message(SEND_ERROR "${file}:${number}: the public header includes \"${header}\", which is "
                         "not a public header (include/ptnsb/): it would not be installed")
      math(EXPR violations "${violations} + 1")
    endif()
    set(internal "")
    if(header MATCHES "^([a-z_]+)/[^/]+$")
      set(prefix ${CMAKE_MATCH_1})
      if(DEFINED allowed_${prefix} AND
         (EXISTS ${SOURCE_DIR}/src/${header} OR EXISTS ${SOURCE_DIR}/${header}))
        set(internal ${prefix})  # an internal header of layer `internal`
      endif()
    endif()
    if(internal)
      if(NOT internal IN_LIST allowed_${layer})
        message(SEND_ERROR "${file}:${number}: layer '${layer}' includes the internal header "
                           "${header}; it may include only: ${allowed_${layer}}")
        math(EXPR violations "${violations} + 1")
      endif()
    elseif(header MATCHES "^ptnsb/([a-z_]+)/")
      set(target ${CMAKE_MATCH_1})
      if(NOT target IN_LIST allowed_${layer})
        message(SEND_ERROR "${file}:${number}: layer '${layer}' includes ${header}; "
                           "it may include only: ${allowed_${layer}}")
        math(EXPR violations "${violations} + 1")
      endif()
    elseif(header MATCHES "^([^/]+)")
      set(top ${CMAKE_MATCH_1})
      if(DEFINED thirdparty_${top})
        set(owners ${thirdparty_${top}})
        list(APPEND owners app)
        if(NOT layer IN_LIST owners)
          message(SEND_ERROR "${file}:${number}: layer '${layer}' includes <${header}>, "
                             "which belongs to layer '${thirdparty_${top}}'")
          math(EXPR violations "${violations} + 1")
        endif()
      endif()
    endif()
  endforeach()
endforeach()

# The same rule as docs/architecture.md states it: its fenced block "```layers" has one line
# "layer: layers it may include besides itself" per layer, and must list what allowed_* lists.
set(doc ${SOURCE_DIR}/docs/architecture.md)
file(STRINGS ${doc} doc_lines)
set(in_block FALSE)
set(doc_layers "")
foreach(line IN LISTS doc_lines)
  if(line MATCHES "^```layers[ \t]*$")
    set(in_block TRUE)
  elseif(in_block AND line MATCHES "^```")
    set(in_block FALSE)
  elseif(in_block AND line MATCHES "^([a-z_]+):[ \t]*(.*)$")
    set(layer ${CMAKE_MATCH_1})
    string(REGEX REPLACE "[ \t]+" ";" listed "${CMAKE_MATCH_2}")
    list(APPEND listed ${layer})
    list(REMOVE_ITEM listed "")
    list(REMOVE_DUPLICATES listed)
    list(SORT listed)
    set(doc_allowed_${layer} ${listed})
    list(APPEND doc_layers ${layer})
  elseif(in_block AND NOT line STREQUAL "")
    message(SEND_ERROR "docs/architecture.md: the layers block has a line that is not "
                       "'layer: layers': '${line}'")
    math(EXPR violations "${violations} + 1")
  endif()
endforeach()
get_cmake_property(variables VARIABLES)
set(rule_layers "")
foreach(variable IN LISTS variables)
  if(variable MATCHES "^allowed_([a-z_]+)$")
    list(APPEND rule_layers ${CMAKE_MATCH_1})
  endif()
endforeach()
if(NOT doc_layers)
  message(SEND_ERROR "docs/architecture.md has no ```layers block (the layer table the layering "
                     "test compares with its allowed_* lists)")
  math(EXPR violations "${violations} + 1")
endif()
set(all_layers ${rule_layers} ${doc_layers})
list(REMOVE_DUPLICATES all_layers)
foreach(layer IN LISTS all_layers)
  set(rule ${allowed_${layer}})
  if(DEFINED allowed_${layer})
    list(APPEND rule ${layer})
    list(REMOVE_DUPLICATES rule)
    list(SORT rule)
  endif()
  if(NOT DEFINED allowed_${layer})
    message(SEND_ERROR "docs/architecture.md lists layer '${layer}', which check_layers.cmake "
                       "has no rule for")
    math(EXPR violations "${violations} + 1")
  elseif(NOT DEFINED doc_allowed_${layer})
    if(doc_layers)
      message(SEND_ERROR "docs/architecture.md's layers block has no line for layer '${layer}'")
      math(EXPR violations "${violations} + 1")
    endif()
  elseif(NOT rule STREQUAL doc_allowed_${layer})
    list(REMOVE_ITEM rule ${layer})
    set(doc_rule ${doc_allowed_${layer}})
    list(REMOVE_ITEM doc_rule ${layer})
    string(REPLACE ";" " " rule "${rule}")
    string(REPLACE ";" " " doc_rule "${doc_rule}")
    message(SEND_ERROR "layer '${layer}': docs/architecture.md says it may include '${doc_rule}', "
                       "check_layers.cmake says '${rule}'")
    math(EXPR violations "${violations} + 1")
  endif()
endforeach()

if(violations GREATER 0)
  message(FATAL_ERROR "layering: ${violations} include(s) or layer table line(s) break the "
                      "layering rule")
endif()
list(LENGTH files file_count)
message(STATUS "layering: ${checked} includes in ${file_count} files follow the layering rule")
