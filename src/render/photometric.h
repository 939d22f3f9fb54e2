#pragma once
/// Photometric units from the radiometric RGB values the solver computes, and false-colour pictures of
/// them with a legend, as lighting tools show them.
///
/// Convention (one place): an RGB radiometric value is read as "white" light of luminous efficacy
/// kDefaultLuminousEfficacy = 179 lm/W (scene/scene.h; equal-energy white over the visible spectrum, the
/// constant Radiance uses; the scene file's `flux` uses the same), weighted by the Rec. 709 luminance
/// coefficients: photometric = 179 × (0.2126 r + 0.7152 g + 0.0722 b). Irradiance (W/m²) → illuminance
/// (lux = lm/m²); radiance (W/m²/sr) → luminance (cd/m² = lm/m²/sr).
#include <string>
#include <vector>

#include "core/rgb.h"
#include "render/image.h"

namespace penumbra {

/// Rec. 709 luminance weighting of an RGB value (same unit as the value).
inline double luminanceWeighted(const Rgb& v) { return 0.2126 * v.r + 0.7152 * v.g + 0.0722 * v.b; }
/// Illuminance in lux of an RGB irradiance in W/m² (the convention above).
double illuminanceLux(const Rgb& irradiance);
/// Luminance in cd/m² of an RGB radiance in W/m²/sr (the convention above).
double luminanceCdM2(const Rgb& radiance);

/// A logarithmic false-colour scale over [lo, hi] (lo > 0): three decades below the decade above the
/// 90th percentile of the positive values, so that the brightest pixels (the lights, a few per cent of a
/// room's picture: reading_room's panel moved a 99th-percentile scale up two decades) saturate instead
/// of compressing the rest.
struct LogScale {
  double lo = 1e-3;
  double hi = 1;
  /// Position of value v on the scale, clamped to [0, 1] (0 for v <= lo).
  double position(double v) const;
};
LogScale logScaleFor(const std::vector<double>& values);

/// The false-colour ramp at position t in [0, 1]: black-blue-cyan-green-yellow-red-white-like (a
/// piecewise linear "jet" with dark ends), as display sRGB in [0, 1].
Rgb falseColourRamp(double t);

/// Writes a false-colour PNG of `values` (width × height, row-major, top row first) with a legend on the
/// right: the ramp, labelled decades of the scale and the unit (e.g. "cd/m²"). Cairo. Throws
/// OutputError(path) when the file cannot be written (nothing is then left under that name).
void writeFalseColourPng(const std::string& path, int width, int height, const std::vector<double>& values,
                         const LogScale& scale, const std::string& unit);

/// luminance.png: the radiance image as luminance (cd/m², the convention above) in false colour with
/// its legend (writeFalseColourPng over logScaleFor).
void writeLuminancePng(const std::string& path, const Image& radiance);

}  // namespace penumbra
