# Writes OUTPUT: every file of SOURCES as a C++ raw string, named by its path under BASE
# (shaders/), in the table that player/shader_sources.cpp assembles programs from.
set(text "// Generated from shaders/ by player/embed_shaders.cmake; do not edit.\n#include \"shader_files.h\"\n\nnamespace cslf {\n\nstd::span<const ShaderFile> shaderFiles() {\n    static const ShaderFile files[] = {\n")
foreach(source ${SOURCES})
  file(RELATIVE_PATH name ${BASE} ${source})
  file(READ ${source} body)
  string(APPEND text "        {\"${name}\", R\"glsl(${body})glsl\"},\n")
endforeach()
string(APPEND text "    };\n    return files;\n}\n\n}  // namespace cslf\n")
file(WRITE ${OUTPUT}.tmp "${text}")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
