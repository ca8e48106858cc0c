#include "models/rates.hpp"

#include <algorithm>
#include <cmath>

namespace uavsec {

double Sinr(double bs_power_w, double bs_gain, double jammer_power_w, double jammer_gain,
            double noise_w) {
  return bs_power_w * bs_gain / (jammer_power_w * jammer_gain + noise_w);
}

// log1p keeps full relative precision when gamma is tiny (eve far away).
double Rate_bps_per_hz(double sinr) { return std::log1p(sinr) / std::log(2.0); }

double SecrecyRate_bps_per_hz(double user_rate, double eve_rate) {
  return std::max(0.0, user_rate - eve_rate);
}

double BoundBsEveDistance_m(double bs_height_m, double horizontal_m, double radius_m) {
  return std::hypot(bs_height_m, std::max(horizontal_m - radius_m, 0.0));
}

double BoundJammerEveDistance_m(double uav_altitude_m, double horizontal_m, double radius_m) {
  return std::hypot(uav_altitude_m, horizontal_m + radius_m);
}

}  // namespace uavsec
