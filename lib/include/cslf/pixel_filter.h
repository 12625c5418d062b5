// Antialiasing as Cycles does it: a pixel is the mean of rays through points of the pixel
// drawn with the density of Cycles' film filter, a Blackman-Harris window 1.5 pixels wide
// (Film > Pixel Filter, its default), in x and in y apart (Cycles samples its filter table
// so). The truth renders use that filter; one ray through each pixel's centre steps at every
// outline. An image of K passes, each an ordinary pinhole camera shifted by a fraction of a
// pixel, is that filter with K samples; the player adds one pass a frame while the camera
// stands still (docs/conventions.md, Antialiasing).
#pragma once

#include <glm/glm.hpp>

#include "cslf/camera.h"
#include "cslf/thin_lens.h"

namespace cslf {

inline constexpr double kCyclesFilterWidth = 1.5;  // pixels: Cycles' default

// The Blackman-Harris window of Cycles' filter of this width (filter_func_blackman_harris over
// the twice as wide table Cycles builds for it: support [-width, width]), 0 outside; not
// normalised.
double blackmanHarris(double x, double width = kCyclesFilterWidth);
// Its distribution: the share of the window's area left of x, 0 to 1.
double blackmanHarrisCdf(double x, double width = kCyclesFilterWidth);

// Offset of pass k (k = 0, 1, ...) from the pixel's centre, in pixels (x right, y down): the
// Halton points of bases 3 and 5, shifted by half so that pass 0 is the centre (a single pass
// is the unfiltered image), through the inverse of the filter's distribution in each axis.
// Bases 3 and 5 leave base 2 to the lens points (thin_lens.h) of the same passes.
glm::dvec2 pixelFilterOffset(int k);

// The camera whose pixel (x, y) looks where `camera`'s pixel (x + offset.x, y + offset.y)
// does: the same eye, its image shifted (Camera::shift) by the offset.
Camera pixelOffsetCamera(const Camera& camera, glm::dvec2 offset);

// Pass k of an image: lens point k (a pinhole when the aperture is 0) and, antialiased,
// pixel offset k. Throws Error on bad lens settings or a negative k.
Camera passCamera(const Camera& camera, const ThinLens& lens, bool antialias, int k);

}  // namespace cslf
