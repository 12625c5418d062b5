// The sample grids: N x N sample points per face (angular), W x W pixels per view (spatial).
#pragma once

#include "cslf/box.h"

namespace cslf {

// Cell centre k of a grid of `count` cells over [0, 1].
template <typename T = double>
constexpr T cellCentre(int k, int count) {
    return (T(k) + T(0.5)) / T(count);
}

// Continuous grid coordinate of x in [0, 1]: cell centre k is at k.
template <typename T>
constexpr T gridCoordinate(T x, int count) {
    return x * T(count) - T(0.5);
}

// The resolution of a light field: N sample points per face side, W pixels per view side.
struct Resolution {
    int angular = 0;  // N
    int spatial = 0;  // W
};

// One captured view: from sample (i, j) of face m toward face n.
struct ViewId {
    int m = 0;
    int i = 0;
    int j = 0;
    int n = 0;
};

}  // namespace cslf
