// The paper's interpolation kernels (equations 7-12) as tap lists over a sample grid: sample
// k of a grid of `count` sits at continuous coordinate a = k. Common subset of C++ and GLSL
// (shaders/shared/README.md); needs interface.glsl's mode and kernel numbers.

// Keys' cubic convolution kernel (paper eq. 9) with a = -0.5: Catmull-Rom.
real keysWeight(real d) {
    real a = -0.5;
    real x = abs(d);
    if (x <= 1.0) return (a + 2.0) * x * x * x - (a + 3.0) * x * x + 1.0;
    if (x <= 2.0) return a * x * x * x - 5.0 * a * x * x + 8.0 * a * x - 4.0 * a;
    return 0.0;
}

// The uniform cubic B-spline kernel (paper eq. 12).
real bsplineWeight(real d) {
    real x = abs(d);
    if (x <= 1.0) return 2.0 / 3.0 - (1.0 - x / 2.0) * x * x;
    if (x <= 2.0) return (2.0 - x) * (2.0 - x) * (2.0 - x) / 6.0;
    return 0.0;
}

// The kernel a paper mode (kNNI .. kCBSI) filters the angular (u, v) grid with.
int angularKernel(int paperMode) {
    return paperMode <= kLI
               ? kNearest
               : (paperMode == kBLI ? kLinear : (paperMode == kBCI ? kKeys : kBSpline));
}

// And the spatial (s, t) grid: nearest for NNI, bilinear for the others.
int spatialKernel(int paperMode) { return paperMode == kNNI ? kNearest : kLinear; }

// Up to four taps along one grid axis.
struct Taps1D {
    int count;
    ivec4 index;  // clamped to the grid
    vec4 weight;
    real base;  // floor(a) before clamping: the first tap is at base (linear), base - 1 (cubic)
};

// The taps of a kernel at grid coordinate a, clamped to the grid's edge.
Taps1D taps1D(int kernel, real a, int count) {
    Taps1D t;
    if (kernel == kNearest) {
        t.count = 1;
        t.index = ivec4(clamp(int(floor(a + 0.5)), 0, count - 1), 0, 0, 0);
        t.weight = vec4(1.0, 0.0, 0.0, 0.0);
        t.base = real(t.index.x);
        return t;
    }
    real base = floor(a);
    real f = a - base;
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
        real d = f - real(q - 1);  // distance from tap i0 - 1 + q
        t.weight[q] = kernel == kKeys ? keysWeight(d) : bsplineWeight(d);
    }
    return t;
}
