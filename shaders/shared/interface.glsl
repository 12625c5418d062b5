// The interface between the library and the shaders: the numbers both sides must agree on.
// Written in the common subset of C++ and GLSL (shaders/shared/README.md): the shaders
// include it, and lib/include/cslf/shader_interface.h includes it into namespace cslf.

// Interpolation modes (cslf::Interp's order): the paper's five, the same five
// depth-corrected, then EBLI.
const int kNNI = 0, kLI = 1, kBLI = 2, kBCI = 3, kCBSI = 4;
const int kDNNI = 5, kDLI = 6, kDBLI = 7, kDBCI = 8, kDCBSI = 9, kEBLI = 10;
const int kInterpCount = 11;

// One-dimensional kernels (cslf::Kernel1D's order).
const int kNearest = 0, kLinear = 1, kKeys = 2, kBSpline = 3;

// The view table (docs/format.md): per view its atlas slot, or one of these markers.
const uint kEmptyView = 0xFFFFFFFFu;    // nothing hit: transparent black
const uint kMissingView = 0xFFFFFFFEu;  // not captured: the ray is uncovered
// The view table texture is this wide: view g at texel (g % width, g / width).
const int kViewTableWidthLog2 = 12;
const int kViewTableWidth = 1 << kViewTableWidthLog2;

// Depth correction (lib/include/cslf/depth_correction.h): refinements of the surface point,
// and how far a tap's depth may be from the point's, in depth texels of the box's longest
// side. Chosen by the bench (docs/conventions.md, "Depth correction").
const int kDepthIterations = 2;
const float kDepthTolerance = 0.5;

// Texture units of the light-field program's samplers.
const int kAtlasUnit = 0;
const int kVolumeUnit = 1;
const int kViewTableUnit = 2;
const int kDepthUnit = 3;
const int kEnvironmentUnit = 4;
const int kDisplayLutUnit = 5;  // the view transform's table (shaders/display_lut.glsl)

// The binding point of the LightFieldUniforms block (shared/light_field_uniforms.glsl).
const int kLightFieldUniformsBinding = 0;
