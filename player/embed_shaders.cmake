# Writes OUTPUT: one C++ raw string per GLSL file in SOURCES (named after the file).
set(text "// Generated from shaders/ by player/embed_shaders.cmake; do not edit.\n#include \"shader_sources.h\"\n\nnamespace {\n")
foreach(source ${SOURCES})
  get_filename_component(name ${source} NAME)
  string(MAKE_C_IDENTIFIER ${name} id)
  file(READ ${source} body)
  string(APPEND text "const char* const k_${id} = R\"glsl(${body})glsl\";\n")
endforeach()
string(APPEND text "}  // namespace\n\nnamespace cslf {\n
std::string lightFieldVertexSource() {
    return std::string(\"#version 450 core\\n\") + k_light_field_vert;
}

std::string lightFieldFragmentSource(int mode, bool volumeLayout, bool sparse, bool environment,
                                     bool uniformGrid, bool bc4Depth, bool log2Codes) {
    return std::string(\"#version 450 core\\n#define CSLF_MODE \") + std::to_string(mode) +
           \"\\n#define CSLF_VOLUME \" + (volumeLayout ? \"1\" : \"0\") +
           \"\\n#define CSLF_SPARSE \" + (sparse ? \"1\" : \"0\") +
           \"\\n#define CSLF_ENVIRONMENT \" + (environment ? \"1\" : \"0\") +
           \"\\n#define CSLF_UNIFORM_GRID \" + (uniformGrid ? \"1\" : \"0\") +
           \"\\n#define CSLF_DEPTH_BC4 \" + (bc4Depth ? \"1\" : \"0\") +
           \"\\n#define CSLF_LOG2_CODES \" + (log2Codes ? \"1\" : \"0\") + \"\\n\" +
           k_common_box_glsl + k_interpolation_glsl + k_environment_glsl + k_light_field_frag +
           k_depth_correction_glsl + k_edge_aware_glsl;
}

std::string backgroundVertexSource() {
    return std::string(\"#version 450 core\\n\") + k_background_vert;
}

std::string backgroundFragmentSource() {
    return std::string(\"#version 450 core\\n#define CSLF_ENVIRONMENT 1\\n\") + k_environment_glsl +
           k_background_frag;
}

std::string lensAverageFragmentSource() {
    return std::string(\"#version 450 core\\n\") + k_lens_average_frag;
}

std::string displayFragmentSource() {
    return std::string(\"#version 450 core\\n\") + k_display_lut_glsl + k_display_transform_frag;
}

std::string displayLutSource() { return k_display_lut_glsl; }

std::string displayOcioFragmentSource(const std::string& ocioFunctions) {
    return std::string(\"#version 450 core\\n\") + ocioFunctions + k_display_ocio_glsl +
           k_display_transform_frag;
}

}  // namespace cslf\n")
file(WRITE ${OUTPUT}.tmp "${text}")
file(RENAME ${OUTPUT}.tmp ${OUTPUT})
