// Depth of field after capture: a thin lens in front of the eye, as Blender's camera DOF
// defines it (aperture f-stop, focus distance along the view axis). A pixel is the mean of
// the rays through K points of the lens disc that meet on the focus plane; each lens point
// is an ordinary (shifted) pinhole camera, so every mode renders it as it renders a view.
#pragma once

#include <vector>

#include "cslf/camera.h"

namespace cslf {

struct ThinLens {
    double apertureRadius = 0.0;  // metres; 0: a pinhole (today's image, exactly)
    double focusDistance = 1.0;   // metres along the view axis to the plane in focus
};

// Blender's aperture radius for an f-stop: the focal length over twice the f-stop, with the
// focal length of a 36 mm sensor fitted to the image's larger side (sensor fit Auto, Blender's
// default) that gives the camera's field of view.
double apertureRadiusForFStop(const Camera& camera, double fStop);

// K >= 1 cameras, one per lens point: the points of a Vogel (golden-angle) spiral over the
// disc, evenly spread for any K without randomness, so frames are reproducible. Each looks
// along the same axis, shifted so that the focus plane is where the pinhole camera sees it.
// A pinhole (radius 0) gives K copies of the camera. Throws Error on bad settings.
std::vector<Camera> lensSampleCameras(const Camera& camera, const ThinLens& lens, int samples);

}  // namespace cslf
