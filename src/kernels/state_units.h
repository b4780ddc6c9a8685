// Units of the DVAE state x_t.
//
// The seed's likelihoods use unit variances (sigma_x = 1 for the decoder, an
// inverse-gamma noise prior whose mean is ~1). Those numbers only make sense if
// one state unit is about the size of the errors they describe, i.e. about a
// centimetre. So:
//  - positions (trans, joints) are stored in centimetres: kStateUnitsPerMetre;
//  - 6D rotations (two columns of a rotation matrix, entries in [-1, 1]) are
//    multiplied by kRotationScale = 50, so one unit is 0.02 of a matrix entry,
//    about 1.1 degrees, which moves the end of a 0.5 m limb by about 1 cm.
// Both kinds of block therefore have comparable, centimetre-like scales.
#pragma once

namespace mdvae {

constexpr double kStateUnitsPerMetre = 100.0;  // centimetres
constexpr double kRotationScale = 50.0;        // 6D entries x 50

}  // namespace mdvae
