// A joint observation (the .npz schema of denoise/observation.h) as plain arrays, read and
// prepared without LibTorch, with the checks and messages of ReadObservation and
// PrepareObservation. PrepareObservationFrames is the preparation itself, which
// denoise/observation.cc's PrepareObservation runs too.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace mdvae {

struct ObservationArrays {
  int64_t frames = 0;
  std::vector<double> joints;  // [N*22*3] metres world (may hold NaN before preparation)
  std::vector<char> mask;      // [N*22] 1 = observed
  double fps = 30.0;
  std::vector<double> betas;   // [B] observed shape; empty: none
};

// Throws mdvae::Error("<path>: ...") for a missing key, joints not [N,22,3], N = 0, a mask of
// another shape, a non-positive frame rate, a coordinate beyond 1 km or implausible betas.
ObservationArrays ReadObservationArrays(const std::string& path);

class Npz;
// The frame rate of an observation or AMASS file: `fps`, `mocap_framerate` or `mocap_frame_rate`;
// throws "<path>: frame rate must be > 0, got ..." / "<path>: missing key 'fps'".
double ReadObservationFps(const Npz& npz, const std::string& path);

// joints [n*22*3] filled in place, observed [n*22] = mask AND finite: every missing entry
// linear in time between the joint's observed frames (held at the ends), a joint never
// observed the mean of the frame's other joints. Throws "<where>: no observed joint in N
// frames" when nothing is observed.
void PrepareObservationFrames(double* joints, const bool* mask, int64_t n, const std::string& where, bool* observed);

// PrepareObservationFrames on a copy; throws "<where>: empty clip (0 frames)" for N = 0.
ObservationArrays PrepareObservationArrays(const ObservationArrays& obs, const std::string& where);

}  // namespace mdvae
