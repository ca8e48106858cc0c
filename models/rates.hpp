#pragma once
/// @file
/// SINR, achievable and secrecy rates (paper eqs. 6-8) and the worst-case
/// distances the paper's eve-rate bound substitutes (eq. 8, conventions).

namespace uavsec {

/// gamma = P_B |h_B^H w_B|^2 / (P_J |h_J^H w_J|^2 + sigma^2) (paper eq. 6).
/// The |.|^2 arguments are the full channel gains (path gain included).
/// @param noise_w > 0 keeps gamma finite.
double Sinr(double bs_power_w, double bs_gain, double jammer_power_w, double jammer_gain,
            double noise_w);

/// log2(1 + gamma) in bit/s/Hz.
double Rate_bps_per_hz(double sinr);

/// [r_u - r_e]^+ (paper eq. 7).
double SecrecyRate_bps_per_hz(double user_rate, double eve_rate);

/// Distance the bound uses for the BS-eve link: the eve as close to the BS as
/// the disk allows, sqrt(H_B^2 + max(rho - eps, 0)^2), with rho the horizontal
/// distance BS -> nominal eve (conventions; the paper's eq. 8 writes
/// |q_B - qe~| - eps, which can go negative inside the disk).
double BoundBsEveDistance_m(double bs_height_m, double horizontal_m, double radius_m);

/// Distance the bound uses for the jammer-eve link: the eve as far from the
/// UAV as the disk allows, sqrt(H_J^2 + (rho + eps)^2).
double BoundJammerEveDistance_m(double uav_altitude_m, double horizontal_m, double radius_m);

}  // namespace uavsec
