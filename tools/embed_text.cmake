# Turns a text file into a C++ source defining `const char* sg::embedded_default_scene()`.
file(READ ${INPUT} CONTENT)
set(DELIM "SGSCENE")
file(WRITE ${OUTPUT}.tmp "// Generated from ${INPUT}; do not edit.\n#include \"core/scene/embedded_scene.h\"\nnamespace sg {\nconst char* embedded_default_scene() {\n  return R\"${DELIM}(${CONTENT})${DELIM}\";\n}\n}  // namespace sg\n")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
