# Turns a text file into a C++ source defining `const char* sg::FUNCTION()`, declared in HEADER.
#   cmake -DINPUT=file -DOUTPUT=out.cpp -DFUNCTION=embedded_default_scene -DHEADER=core/scene/embedded_scene.h -P embed_text.cmake
file(READ ${INPUT} CONTENT)
set(DELIM "SGTEXT")
string(FIND "${CONTENT}" ")${DELIM}\"" CLASH)
if(NOT CLASH EQUAL -1)
  message(FATAL_ERROR "${INPUT} contains the raw-string delimiter )${DELIM}\"")
endif()
file(WRITE ${OUTPUT}.tmp "// Generated from ${INPUT}; do not edit.\n#include \"${HEADER}\"\nnamespace sg {\nconst char* ${FUNCTION}() {\n  return R\"${DELIM}(${CONTENT})${DELIM}\";\n}\n}  // namespace sg\n")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
