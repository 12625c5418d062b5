// The kernels and tap lists of lib/include/cslf/interpolation.h.
const int kNNI = 0, kLI = 1, kBLI = 2, kBCI = 3, kCBSI = 4;
const int kNearest = 0, kLinear = 1, kKeys = 2, kBSpline = 3;

float keysWeight(float d) {
    const float a = -0.5;
    float x = abs(d);
    if (x <= 1.0) return (a + 2.0) * x * x * x - (a + 3.0) * x * x + 1.0;
    if (x <= 2.0) return a * x * x * x - 5.0 * a * x * x + 8.0 * a * x - 4.0 * a;
    return 0.0;
}

float bsplineWeight(float d) {
    float x = abs(d);
    if (x <= 1.0) return 2.0 / 3.0 - (1.0 - x / 2.0) * x * x;
    if (x <= 2.0) return (2.0 - x) * (2.0 - x) * (2.0 - x) / 6.0;
    return 0.0;
}

int angularKernel(int mode) {
    return mode <= kLI ? kNearest : (mode == kBLI ? kLinear : (mode == kBCI ? kKeys : kBSpline));
}

struct Taps1D {
    int count;
    ivec4 index;   // clamped to the grid
    vec4 weight;
    float base;    // floor(a) before clamping: the first tap is at base (linear), base - 1 (cubic)
};

Taps1D taps1D(int kernel, float a, int count) {
    Taps1D t;
    if (kernel == kNearest) {
        t.count = 1;
        t.index = ivec4(clamp(int(floor(a + 0.5)), 0, count - 1), 0, 0, 0);
        t.weight = vec4(1.0, 0.0, 0.0, 0.0);
        t.base = float(t.index[0]);
        return t;
    }
    float base = floor(a);
    float f = a - base;
    int i0 = int(base);
    t.base = base;
    if (kernel == kLinear) {
        t.count = 2;
        t.index = clamp(ivec4(i0, i0 + 1, 0, 0), 0, count - 1);
        t.weight = vec4(1.0 - f, f, 0.0, 0.0);
        return t;
    }
    t.count = 4;
    t.index = clamp(ivec4(i0 - 1, i0, i0 + 1, i0 + 2), 0, count - 1);
    for (int q = 0; q < 4; ++q) {
        float d = f - float(q - 1);
        t.weight[q] = kernel == kKeys ? keysWeight(d) : bsplineWeight(d);
    }
    return t;
}
