#pragma once
// sRGB8: the standard sRGB transfer function (IEC 61966-2-1) quantised to 8 bits per channel.
// Linear values are clamped to [0, 1] first; NaN and negatives store 0, +inf and > 1 store 255.
// Used both as an HDR "format" (the LDR baseline: everything above 1 is lost) and for the
// display output after tone mapping.

#include <cstdint>

namespace s3d {

// The sRGB transfer function on [0, 1] (no quantisation): 12.92*c below 0.0031308, else
// 1.055*c^(1/2.4) - 0.055. Input outside [0, 1] (or NaN) is clamped first (NaN -> 0).
double srgbFromLinear(double linear);
// Its inverse: v/12.92 below 0.04045, else ((v + 0.055)/1.055)^2.4. Clamps v to [0, 1].
double linearFromSrgb(double encoded);

// The 8-bit code round(255 * srgbFromLinear(clamp(linear, 0, 1))), ties rounding up.
// Exact: compared against the 255 decision thresholds computed in double, not via powf.
std::uint8_t encodeSrgb8(float linear);
// linearFromSrgb(code / 255) as float (a 256-entry table).
float decodeSrgb8(std::uint8_t code);

}  // namespace s3d
