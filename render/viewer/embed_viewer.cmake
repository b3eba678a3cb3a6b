# Builds the viewer's template for the program: viewer.html.in with viewer.js inlined, as one raw
# string literal in a generated C++ file (src/CMakeLists.txt runs this at build time, so an edit
# of either file is picked up by the next build). src/workflow/viewer.cpp puts the run's data in
# place of @PTNSB_VIEWER_DATA@.
#   cmake -DHTML=viewer.html.in -DJS=viewer.js -DOUTPUT=embedded_viewer.cpp -P embed_viewer.cmake
file(READ ${HTML} html)
file(READ ${JS} js)
# The code sits inside <script>: it must not close it, nor end the raw string literal.
string(TOLOWER "${js}" js_lower)
string(FIND "${js_lower}" "</script" closes)
if(NOT closes EQUAL -1)
  message(FATAL_ERROR "${JS} contains '</script', which would end the page's <script> early")
endif()
string(FIND "${html}${js}" ")ptnsb_viewer\"" ends)
if(NOT ends EQUAL -1)
  message(FATAL_ERROR "${HTML} or ${JS} contains ')ptnsb_viewer\"', the generated literal's end")
endif()
string(FIND "${html}" "@PTNSB_VIEWER_DATA@" data_marker)
string(FIND "${html}" "@PTNSB_VIEWER_JS@" js_marker)
if(data_marker EQUAL -1 OR js_marker EQUAL -1)
  message(FATAL_ERROR "${HTML} needs the markers @PTNSB_VIEWER_DATA@ and @PTNSB_VIEWER_JS@")
endif()
string(REPLACE "@PTNSB_VIEWER_JS@" "${js}" page "${html}")
set(content "// Generated from render/viewer/viewer.html.in and viewer.js by embed_viewer.cmake. Do not edit.
#include <string_view>
namespace ptnsb::workflow {
std::string_view embedded_viewer_template() {
  return R\"ptnsb_viewer(${page})ptnsb_viewer\";
}
}  // namespace ptnsb::workflow
")
# Rewritten only when it changes, so that an unrelated build does not recompile it.
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} old)
  if(old STREQUAL content)
    return()
  endif()
endif()
file(WRITE ${OUTPUT} "${content}")
