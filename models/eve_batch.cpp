// Highway's dynamic dispatch compiles this file once per instruction set:
// foreach_target.h includes it again (HWY_TARGET_INCLUDE, found through
// the -iquote of this one source in CMakeLists.txt) with HWY_NAMESPACE set
// to each target, and the HWY_ONCE part at the end, compiled once, picks
// the best one at run time.
#include "models/eve_batch.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstddef>
#include <stdexcept>

#ifndef UAVSEC_EVE_BATCH_LINK_
#define UAVSEC_EVE_BATCH_LINK_
namespace uavsec::eve_batch_detail {

// One transmitter's link to ground points (x, y, 0), without the map:
//   power = scale_w * d^-alpha * |g(u)^H w|^2,   u = (p - origin) / d
// in the transmitter's array frame (axes as world vectors). The BS's ULA is
// the case ny = 1 with a zero y axis.
struct Link {
  double origin[3];
  double x_axis[3];
  double y_axis[3];
  const std::complex<double>* w;  // nx * ny coefficients, k = a * ny + b
  int nx;
  int ny;
  double scale_w;  // transmit power times beta0
  double alpha;
  double re(int k) const { return w[k].real(); }
  double im(int k) const { return w[k].imag(); }
};

// The same in single precision, for seeding only (JammingBatchF32): the
// points and the origin relative to a reference point near them, so that
// float coordinates keep ~1e-5 m.
struct LinkF32 {
  float origin[3];
  float x_axis[3];
  float y_axis[3];
  const float* w;  // 2 nx ny: re, im of coefficient k at 2k, 2k + 1
  int nx;
  int ny;
  float scale_w;
  float alpha;
  float re(int k) const { return w[2 * k]; }
  float im(int k) const { return w[2 * k + 1]; }
};

}  // namespace uavsec::eve_batch_detail
#endif

#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "eve_batch.cpp"
#include <hwy/foreach_target.h>  // IWYU pragma: keep

#include <hwy/contrib/math/math-inl.h>
#include <hwy/aligned_allocator.h>
#include <hwy/highway.h>

HWY_BEFORE_NAMESPACE();
namespace uavsec::HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;
using eve_batch_detail::Link;

// Scratch for a padded tail: `count` vectors of `lanes` values of T,
// aligned, on the stack up to 16 doubles' worth per vector (x86 has at most
// 8 doubles or 16 floats per vector; wider scalable vectors take the heap).
template <class T = double>
class TailBuffer {
 public:
  TailBuffer(std::size_t lanes, std::size_t count) : lanes_(lanes) {
    if (lanes * count > kStack) {
      heap_ = hwy::AllocateAligned<T>(lanes * count);
      data_ = heap_.get();
    }
  }
  TailBuffer(const TailBuffer&) = delete;  // data_ may point into stack_
  TailBuffer& operator=(const TailBuffer&) = delete;
  T* operator[](std::size_t k) { return data_ + k * lanes_; }

 private:
  static constexpr std::size_t kStack = 5 * 16 * sizeof(double) / sizeof(T);
  std::size_t lanes_;
  HWY_ALIGN T stack_[kStack];
  hwy::AlignedFreeUniquePtr<T[]> heap_;
  T* data_{stack_};
};

// The power at (x, y, 0); the array gain g^H w (re, im) in gain_r, gain_i.
// In the precision of D (double, or float with a LinkF32).
template <class D, class L>
HWY_INLINE hn::Vec<D> LinkPower(D d, const L& l, hn::Vec<D> x, hn::Vec<D> y, hn::Vec<D>& gain_r,
                                hn::Vec<D>& gain_i) {
  using V = hn::Vec<D>;
  using T = hn::TFromD<D>;
  auto c = [d](double v) { return hn::Set(d, static_cast<T>(v)); };
  const V dx = hn::Sub(x, c(l.origin[0]));
  const V dy = hn::Sub(y, c(l.origin[1]));
  const V dz = c(-l.origin[2]);
  const V d2 = hn::MulAdd(dx, dx, hn::MulAdd(dy, dy, hn::Mul(dz, dz)));
  const V inv = hn::Div(c(1.0), hn::Sqrt(d2));
  const V ux = hn::Mul(hn::MulAdd(c(l.x_axis[0]), dx, hn::MulAdd(c(l.x_axis[1]), dy, hn::Mul(c(l.x_axis[2]), dz))), inv);
  // conj(g_k) = conj(e_x)^a conj(e_y)^b with conj(e) = exp(-j pi u): the
  // recurrence of UniformPlanarArray::Gain, lane by lane.
  const V ax = hn::Mul(c(-3.14159265358979323846), ux);
  const V exr = hn::Cos(d, ax), exi = hn::Sin(d, ax);
  V eyr = c(1.0), eyi = hn::Zero(d);
  if (l.ny > 1) {
    const V uy =
        hn::Mul(hn::MulAdd(c(l.y_axis[0]), dx, hn::MulAdd(c(l.y_axis[1]), dy, hn::Mul(c(l.y_axis[2]), dz))), inv);
    const V ay = hn::Mul(c(-3.14159265358979323846), uy);
    eyr = hn::Cos(d, ay);
    eyi = hn::Sin(d, ay);
  }
  V sum_r = hn::Zero(d), sum_i = hn::Zero(d);
  V px_r = c(1.0), px_i = hn::Zero(d);
  for (int a = 0; a < l.nx; ++a) {
    const int row = a * l.ny;
    V rr = c(l.re(row + l.ny - 1)), ri = c(l.im(row + l.ny - 1));
    for (int b = l.ny - 2; b >= 0; --b) {
      const V tr = hn::Add(hn::NegMulAdd(ri, eyi, hn::Mul(rr, eyr)), c(l.re(row + b)));
      ri = hn::Add(hn::MulAdd(rr, eyi, hn::Mul(ri, eyr)), c(l.im(row + b)));
      rr = tr;
    }
    sum_r = hn::Add(sum_r, hn::NegMulAdd(px_i, ri, hn::Mul(px_r, rr)));
    sum_i = hn::Add(sum_i, hn::MulAdd(px_r, ri, hn::Mul(px_i, rr)));
    const V nr = hn::NegMulAdd(px_i, exi, hn::Mul(px_r, exr));
    px_i = hn::MulAdd(px_r, exi, hn::Mul(px_i, exr));
    px_r = nr;
  }
  gain_r = sum_r;
  gain_i = sum_i;
  const V gain_sq = hn::MulAdd(sum_r, sum_r, hn::Mul(sum_i, sum_i));
  // d^-alpha = (d^2)^(-alpha/2) = exp(-alpha/2 log d^2), as the scalar pow.
  const V path = hn::Exp(d, hn::Mul(c(-0.5 * l.alpha), hn::Log(d, d2)));
  return hn::Mul(hn::Mul(c(l.scale_w), path), gain_sq);
}

// out[i] = the power at point i; with gain_re and gain_im (else null) also
// the array gain there.
template <class T, class L>
void LinkPowersT(const L& l, const T* HWY_RESTRICT x, const T* HWY_RESTRICT y, std::size_t n, T* HWY_RESTRICT out,
                 T* HWY_RESTRICT gain_re, T* HWY_RESTRICT gain_im) {
  const hn::ScalableTag<T> d;
  using V = hn::Vec<decltype(d)>;
  const std::size_t lanes = hn::Lanes(d);
  const bool gains = gain_re != nullptr;
  std::size_t i = 0;
  V gr, gi;
  for (; i + lanes <= n; i += lanes) {
    hn::StoreU(LinkPower(d, l, hn::LoadU(d, x + i), hn::LoadU(d, y + i), gr, gi), d, out + i);
    if (gains) {
      hn::StoreU(gr, d, gain_re + i);
      hn::StoreU(gi, d, gain_im + i);
    }
  }
  if (i == n) return;
  // The tail in a full vector, padded with its last point: the same
  // instructions as every other point, so no value depends on where in a
  // batch it was.
  const std::size_t rest = n - i;
  TailBuffer<T> buf(lanes, 5);
  T *bx = buf[0], *by = buf[1], *bo = buf[2], *br = buf[3], *bi = buf[4];
  for (std::size_t j = 0; j < lanes; ++j) {
    bx[j] = x[i + std::min(j, rest - 1)];
    by[j] = y[i + std::min(j, rest - 1)];
  }
  hn::Store(LinkPower(d, l, hn::Load(d, bx), hn::Load(d, by), gr, gi), d, bo);
  std::copy(bo, bo + rest, out + i);
  if (gains) {
    hn::Store(gr, d, br);
    hn::Store(gi, d, bi);
    std::copy(br, br + rest, gain_re + i);
    std::copy(bi, bi + rest, gain_im + i);
  }
}

void LinkPowers(const Link& l, const double* HWY_RESTRICT x, const double* HWY_RESTRICT y, std::size_t n,
                double* HWY_RESTRICT out, double* HWY_RESTRICT gain_re, double* HWY_RESTRICT gain_im) {
  LinkPowersT(l, x, y, n, out, gain_re, gain_im);
}

void LinkPowersF32(const eve_batch_detail::LinkF32& l, const float* HWY_RESTRICT x, const float* HWY_RESTRICT y,
                   std::size_t n, float* HWY_RESTRICT out, float* HWY_RESTRICT gain_re, float* HWY_RESTRICT gain_im) {
  LinkPowersT(l, x, y, n, out, gain_re, gain_im);
}

template <class D>
HWY_INLINE void SecrecyStep(D d, hn::Vec<D> rate_user, hn::Vec<D> noise, hn::Vec<D> inv_ln2, const double* s,
                            const double* j, double* sum, double* outage) {
  using V = hn::Vec<D>;
  const V sinr = hn::Div(hn::LoadU(d, s), hn::Add(hn::LoadU(d, j), noise));
  // std::max(0.0, x) of the scalar code, NaN included: (0 < x) ? x : 0
  // (x86's max instruction would return the NaN).
  const V diff = hn::Sub(rate_user, hn::Mul(hn::Log1p(d, sinr), inv_ln2));
  const V r_sec = hn::IfThenElseZero(hn::Lt(hn::Zero(d), diff), diff);
  hn::StoreU(hn::Add(hn::LoadU(d, sum), r_sec), d, sum);
  const V in_outage = hn::IfThenElseZero(hn::Eq(r_sec, hn::Zero(d)), hn::Set(d, 1.0));
  hn::StoreU(hn::Add(hn::LoadU(d, outage), in_outage), d, outage);
}

void SecrecyRates(double rate_user, double noise_w, const double* HWY_RESTRICT s, const double* HWY_RESTRICT j,
                  std::size_t n, double* HWY_RESTRICT sum, double* HWY_RESTRICT outage) {
  const hn::ScalableTag<double> d;
  const std::size_t lanes = hn::Lanes(d);
  const auto ru = hn::Set(d, rate_user), noise = hn::Set(d, noise_w), inv_ln2 = hn::Set(d, 1.0 / std::log(2.0));
  std::size_t i = 0;
  for (; i + lanes <= n; i += lanes) SecrecyStep(d, ru, noise, inv_ln2, s + i, j + i, sum + i, outage + i);
  if (i == n) return;
  // The tail padded, as in LinkPowers.
  const std::size_t rest = n - i;
  TailBuffer<> buf(lanes, 4);
  double *bs = buf[0], *bj = buf[1], *bsum = buf[2], *bout = buf[3];
  for (std::size_t k = 0; k < lanes; ++k) {
    const std::size_t at = i + std::min(k, rest - 1);
    bs[k] = s[at];
    bj[k] = j[at];
    bsum[k] = sum[at];
    bout[k] = outage[at];
  }
  SecrecyStep(d, ru, noise, inv_ln2, bs, bj, bsum, bout);
  std::copy(bsum, bsum + rest, sum + i);
  std::copy(bout, bout + rest, outage + i);
}

const char* InstructionSet() { return hwy::TargetName(HWY_TARGET); }

}  // namespace uavsec::HWY_NAMESPACE
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace uavsec {

HWY_EXPORT(LinkPowers);
HWY_EXPORT(LinkPowersF32);
HWY_EXPORT(SecrecyRates);
HWY_EXPORT(InstructionSet);

namespace {

eve_batch_detail::Link MakeLink(const Eigen::Vector3d& origin, const Eigen::Vector3d& x_axis,
                                const Eigen::Vector3d& y_axis, const Eigen::VectorXcd& w, int nx, int ny,
                                double scale_w, double alpha) {
  eve_batch_detail::Link l{};
  for (int k = 0; k < 3; ++k) {
    l.origin[k] = origin[k];
    l.x_axis[k] = x_axis[k];
    l.y_axis[k] = y_axis[k];
  }
  l.w = w.data();
  l.nx = nx;
  l.ny = ny;
  l.scale_w = scale_w;
  l.alpha = alpha;
  return l;
}

// Multiplies each power by its link's map factor: from `links` where it
// knows it (the same number as the ray: models/link_factor_map.hpp), else
// by the ray. `links` must be a map from `node`.
void ApplyLinkFactors(const Environment& env, const Eigen::Vector3d& node, const LinkFactorMap* links,
                      const double* x_m, const double* y_m, std::size_t n, double* power_w) {
  if (!LinkFactorMap::Serves(links, node)) {
    for (std::size_t i = 0; i < n; ++i) power_w[i] *= env.LinkPowerFactor(node, Eigen::Vector3d(x_m[i], y_m[i], 0.0));
    return;
  }
  for (std::size_t i = 0; i < n; ++i) power_w[i] *= links->Factor(env, x_m[i], y_m[i]);
}

}  // namespace

void EveSignalsBatch(const SlotScorer& scorer, const double* x_m, const double* y_m, std::size_t n,
                     double* signal_w, const LinkFactorMap* bs_links) {
  if (n == 0) return;
  const Scenario& s = scorer.scenario();
  const Eigen::Vector3d& q_B = s.base_station.position_m;
  // The ULA lies along world x: only u_x enters (SlotScorer::EveSignal_w).
  const eve_batch_detail::Link l =
      MakeLink(q_B, Eigen::Vector3d::UnitX(), Eigen::Vector3d::Zero(), scorer.bs_beam(), scorer.bs_array().nx(), 1,
               s.base_station.power_w * s.beta0(), s.path_loss.bs_eve);
  HWY_DYNAMIC_DISPATCH(LinkPowers)(l, x_m, y_m, n, signal_w, nullptr, nullptr);
  if (const Environment* env = scorer.environment()) ApplyLinkFactors(*env, q_B, bs_links, x_m, y_m, n, signal_w);
}

void JammingPowersBatch(const SlotScorer& scorer, const SlotState& slot, const double* x_m, const double* y_m,
                        std::size_t n, double* jam_w, const LinkFactorMap* uav_links) {
  JammingBatch(scorer, slot, x_m, y_m, n, jam_w, nullptr, nullptr, uav_links);
}

void JammingBatch(const SlotScorer& scorer, const SlotState& slot, const double* x_m, const double* y_m,
                  std::size_t n, double* jam_w, double* gain_re, double* gain_im, const LinkFactorMap* uav_links) {
  if (n == 0) return;
  if ((gain_re == nullptr) != (gain_im == nullptr)) throw std::logic_error("JammingBatch: give both gain arrays or none");
  const Scenario& s = scorer.scenario();
  const UniformPlanarArray& ma = scorer.ma_array();
  if (slot.w_J.size() != ma.size()) throw std::logic_error("JammingBatch: the slot's beam does not fit the array");
  const eve_batch_detail::Link l = MakeLink(slot.q_J_m, slot.x_axis_W, slot.y_axis_W, slot.w_J, ma.nx(), ma.ny(),
                                            s.jammer.power_w * s.beta0(), s.path_loss.jammer_eve);
  HWY_DYNAMIC_DISPATCH(LinkPowers)(l, x_m, y_m, n, jam_w, gain_re, gain_im);
  if (const Environment* env = scorer.environment()) ApplyLinkFactors(*env, slot.q_J_m, uav_links, x_m, y_m, n, jam_w);
}

void JammingBatchF32(const SlotScorer& scorer, const SlotState& slot, const Eigen::Vector2d& reference_m,
                     const float* dx_m, const float* dy_m, std::size_t n, const float* w_j, float* jam_w,
                     float* gain_re, float* gain_im) {
  if (n == 0) return;
  if (scorer.environment() != nullptr) {
    throw std::logic_error("JammingBatchF32: over open ground only (it applies no link factor)");
  }
  const Scenario& s = scorer.scenario();
  const UniformPlanarArray& ma = scorer.ma_array();
  eve_batch_detail::LinkF32 l{};
  for (int k = 0; k < 3; ++k) {
    const double ref = k < 2 ? reference_m[k] : 0.0;
    l.origin[k] = static_cast<float>(slot.q_J_m[k] - ref);
    l.x_axis[k] = static_cast<float>(slot.x_axis_W[k]);
    l.y_axis[k] = static_cast<float>(slot.y_axis_W[k]);
  }
  l.w = w_j;
  l.nx = ma.nx();
  l.ny = ma.ny();
  l.scale_w = static_cast<float>(s.jammer.power_w * s.beta0());
  l.alpha = static_cast<float>(s.path_loss.jammer_eve);
  HWY_DYNAMIC_DISPATCH(LinkPowersF32)(l, dx_m, dy_m, n, jam_w, gain_re, gain_im);
}

void AddSecrecyRates(double rate_user_bps_per_hz, double noise_eve_w, const double* signal_w, const double* jam_w,
                     std::size_t n, double* secrecy_sum_bps_per_hz, double* outage_slots) {
  if (n == 0) return;
  HWY_DYNAMIC_DISPATCH(SecrecyRates)(rate_user_bps_per_hz, noise_eve_w, signal_w, jam_w, n, secrecy_sum_bps_per_hz,
                                     outage_slots);
}

const char* EveBatchInstructionSet() { return HWY_DYNAMIC_DISPATCH(InstructionSet)(); }

}  // namespace uavsec
#endif  // HWY_ONCE
