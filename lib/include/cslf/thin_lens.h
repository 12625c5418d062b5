// Depth of field after capture: a thin lens in front of the eye, as Blender's camera DOF
// defines it (aperture f-stop, focus distance along the view axis). A pixel is the mean of
// the rays through K points of the lens disc that meet on the focus plane; each lens point
// is an ordinary (shifted) pinhole camera, so every mode renders it as it renders a view.
#pragma once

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

// Lens point k (k = 0, 1, 2, ...) of a progressive sequence over the disc: the golden angle
// k times round, at the radius of the base-2 radical inverse of k (area-uniform), so that any
// first K points are spread evenly: the player accumulates them one per frame and its image
// after K frames is the headless image with K samples. Point 0 is the centre: the pinhole.
// The camera looks along the same axis from the lens point, shifted so that the focus plane
// is where the pinhole sees it. Throws Error on bad settings.
Camera lensSampleCamera(const Camera& camera, const ThinLens& lens, int k);

}  // namespace cslf
