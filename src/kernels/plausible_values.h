// Values no human body can have, refused where motion enters the program (AMASS and
// observation readers) with a line that names the file, the array, the frame and the value,
// instead of being denoised into something that looks like an answer. Why these bounds: a
// capture volume is tens of metres, so a coordinate beyond 1 km is a unit or export error
// (millimetres read as metres, say); SMPL shape coefficients are standard deviations of the
// shape space, and |beta| > 10 is far outside any body it was fitted to.
// LibTorch-free (buffers); motion/plausible_values.h has the tensor forms.
#pragma once

#include <cstdint>
#include <string>

namespace mdvae {

inline constexpr double kMaxCoordinateMetres = 1000.0;
inline constexpr double kMaxAbsBeta = 10.0;

// values [frames * per_frame] in metres: throws mdvae::Error("<where>: '<name>' has a
// coordinate of <v> m at frame <f>, beyond 1 km: ...") for the first finite |value| >
// kMaxCoordinateMetres (frames numbered from first_frame). Non-finite values are left to the callers' own checks (observations
// treat them as missing).
void CheckCoordinatesWithinReach(const double* values, int64_t frames, int64_t per_frame, const std::string& name,
                                 const std::string& where, int64_t first_frame = 0);

// betas [count]: throws for the first |beta| > kMaxAbsBeta or non-finite beta.
void CheckBetasPlausible(const double* betas, int64_t count, const std::string& name, const std::string& where);

}  // namespace mdvae
