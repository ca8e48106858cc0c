#pragma once
/// @file
/// The eve's link at many ground points per call, SIMD across the points:
/// what Monte Carlo (thousands of trials per slot) and the worst-case grid
/// evaluate millions of times. Google Highway (Debian's libhwy-dev) picks at
/// run time the widest instruction set the CPU has (AVX-512, AVX2, SSE4,
/// ...) and supplies the vector sin, cos, exp, log and log1p; the binary
/// stays portable. docs/performance.md says why Highway and what it gained.
///
/// SlotScorer's scalar EveSignal_w / JammingAt stay the reference: the
/// batched values agree with them to ~1e-15 relative (tests hold 1e-12;
/// only the vector math functions' last bits and FMA contraction differ).
///
/// Determinism: every point is computed in its own SIMD lane by the same
/// instructions, wherever it sits in the batch (a short batch is padded, not
/// finished by scalar code), so a point's value does not depend on the
/// batch it came in, and Monte Carlo stays bit-identical across thread
/// counts, ranks and resumes. Two CPUs with different instruction sets may
/// differ in the last bits, like two BLAS builds.
///
/// Thread safety: the functions read only their arguments; safe from many
/// threads at once.

#include <cstddef>

#include "models/link_factor_map.hpp"
#include "models/slot_scorer.hpp"

namespace uavsec {

/// BS signal [W] at each ground point (x[i], y[i], 0): SlotScorer::
/// EveSignal_w for every i, the map's BS -> eve factor included. In a city,
/// `bs_links` (a LinkFactorMap from the BS, optional) answers the points it
/// proves without a ray: the same factor, so the same numbers, faster.
void EveSignalsBatch(const SlotScorer& scorer, const double* x_m, const double* y_m, std::size_t n,
                     double* signal_w, const LinkFactorMap* bs_links = nullptr);

/// Jamming power [W] at each ground point in `slot`: SlotScorer::JammingAt(
/// slot, x[i], y[i]).power_w for every i, the map's UAV -> eve factor
/// included (the ray casts stay scalar, one per point; `uav_links`, a
/// LinkFactorMap from this slot's UAV position, optional, spares the rays it
/// proves, as in EveSignalsBatch).
void JammingPowersBatch(const SlotScorer& scorer, const SlotState& slot, const double* x_m, const double* y_m,
                        std::size_t n, double* jam_w, const LinkFactorMap* uav_links = nullptr);

/// JammingPowersBatch, and with gain_re and gain_im (both or neither: null)
/// also the array gain g_Je^H w_J at each point (JammingAt's array_gain):
/// what the worst-case search's grid needs for its winding numbers.
void JammingBatch(const SlotScorer& scorer, const SlotState& slot, const double* x_m, const double* y_m,
                  std::size_t n, double* jam_w, double* gain_re, double* gain_im,
                  const LinkFactorMap* uav_links = nullptr);

/// JammingBatch in single precision over open ground, for seeding a search
/// only (the worst-case grid's winding numbers and local extrema; every
/// value a search reports is recomputed in double): points at
/// reference_m + (dx_m[i], dy_m[i]) on the ground, w_j the slot's beam as
/// 2 nx ny floats (re, im of entry k at 2k, 2k + 1). Relative coordinates
/// keep float's ~1e-7 to ~1e-5 m near the disk. Twice the lanes of the
/// double kernel, and cheaper vector math: about 2x the points per second.
/// @throws std::logic_error in a city (it would apply no link factor).
void JammingBatchF32(const SlotScorer& scorer, const SlotState& slot, const Eigen::Vector2d& reference_m,
                     const float* dx_m, const float* dy_m, std::size_t n, const float* w_j, float* jam_w,
                     float* gain_re, float* gain_im);

/// One slot's secrecy rates added up per point: for each i,
///   r_sec = max(0, rate_user - log2(1 + signal_w[i] / (jam_w[i] + noise_w)))
/// is added to secrecy_sum[i], and outage_slots[i] grows by 1 where r_sec is
/// 0 (a count kept in a double: exact to 2^53).
void AddSecrecyRates(double rate_user_bps_per_hz, double noise_eve_w, const double* signal_w, const double* jam_w,
                     std::size_t n, double* secrecy_sum_bps_per_hz, double* outage_slots);

/// The instruction set the batched functions run on here ("AVX3", "AVX2",
/// "SSE4", "EMU128", ...: Highway's names), for run-info and benchmarks.
const char* EveBatchInstructionSet();

}  // namespace uavsec
