#include "sim/ode_integrator.hpp"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <exception>
#include <stdexcept>
#include <string>

namespace uavsec {
namespace {

// SUNDIALS returns negative codes on failure (SUNDIALS examples' check_flag).
void Check(int flag, const char* function) {
  if (flag < 0) throw std::runtime_error(std::string("SUNDIALS ") + function + " failed with code " + std::to_string(flag));
}

template <typename T>
T* CheckPtr(T* ptr, const char* function) {
  if (ptr == nullptr) throw std::runtime_error(std::string("SUNDIALS ") + function + " returned null");
  return ptr;
}

}  // namespace

struct OdeIntegrator::Impl {
  int size = 0;
  Rhs rhs;
  double rtol = 0, atol = 0;
  SUNContext ctx = nullptr;
  N_Vector y = nullptr;
  void* mem = nullptr;
  std::exception_ptr error;  // thrown by rhs inside SUNDIALS
  long steps_before_reset = 0, rhs_before_reset = 0;

  static int Callback(sunrealtype t, N_Vector y, N_Vector ydot, void* user) {
    auto* self = static_cast<Impl*>(user);
    try {
      self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot));
      return 0;
    } catch (...) {
      self->error = std::current_exception();
      return -1;  // unrecoverable: ERKStepEvolve returns ARK_RHSFUNC_FAIL
    }
  }

  ~Impl() {
    if (mem) ERKStepFree(&mem);
    if (y) N_VDestroy(y);
    if (ctx) SUNContext_Free(&ctx);
  }
};

OdeIntegrator::OdeIntegrator(int size, Rhs rhs, double rtol, double atol) : impl_(std::make_unique<Impl>()) {
  // Preconditions of the caller (the engine; the tolerances are validated
  // RotorDynamicsParams): bugs, not input.
  if (size < 1) throw std::logic_error("OdeIntegrator: size must be >= 1");
  if (!(rtol > 0) || !(atol > 0)) throw std::logic_error("OdeIntegrator: rtol and atol must be > 0");
  impl_->size = size;
  impl_->rhs = std::move(rhs);
  impl_->rtol = rtol;
  impl_->atol = atol;
  Check(SUNContext_Create(nullptr, &impl_->ctx), "SUNContext_Create");
  impl_->y = CheckPtr(N_VNew_Serial(size, impl_->ctx), "N_VNew_Serial");
  y_ = Eigen::VectorXd::Zero(size);
  N_VConst(0.0, impl_->y);
  impl_->mem = CheckPtr(ERKStepCreate(&Impl::Callback, 0.0, impl_->y, impl_->ctx), "ERKStepCreate");
  Check(ERKStepSetUserData(impl_->mem, impl_.get()), "ERKStepSetUserData");
  Check(ERKStepSStolerances(impl_->mem, rtol, atol), "ERKStepSStolerances");
  // Per AdvanceTo call. A slot of a well-posed mission takes tens of steps;
  // this bounds a stiff one (huge controller gains) to seconds, not minutes.
  Check(ERKStepSetMaxNumSteps(impl_->mem, 20000), "ERKStepSetMaxNumSteps");
}

OdeIntegrator::~OdeIntegrator() = default;

void OdeIntegrator::Reset(double t0, const Eigen::VectorXd& y0) {
  if (y0.size() != impl_->size) throw std::logic_error("OdeIntegrator::Reset: state has the wrong size");
  const Stats s = stats();
  impl_->steps_before_reset = s.steps;
  impl_->rhs_before_reset = s.rhs_evals;
  Eigen::Map<Eigen::VectorXd>(N_VGetArrayPointer(impl_->y), impl_->size) = y0;
  Check(ERKStepReInit(impl_->mem, &Impl::Callback, t0, impl_->y), "ERKStepReInit");
  t_ = t0;
  y_ = y0;
}

const Eigen::VectorXd& OdeIntegrator::AdvanceTo(double t_out) {
  if (t_out == t_) return y_;
  Check(ERKStepSetStopTime(impl_->mem, t_out), "ERKStepSetStopTime");
  sunrealtype t_reached = t_;
  const int flag = ERKStepEvolve(impl_->mem, t_out, impl_->y, &t_reached, ARK_NORMAL);
  if (impl_->error) {
    std::exception_ptr e = impl_->error;
    impl_->error = nullptr;
    std::rethrow_exception(e);
  }
  Check(flag, "ERKStepEvolve");
  t_ = t_reached;
  y_ = Eigen::Map<const Eigen::VectorXd>(N_VGetArrayPointer(impl_->y), impl_->size);
  return y_;
}

OdeIntegrator::Stats OdeIntegrator::stats() const {
  // ERKStepReInit zeroes SUNDIALS' counters; keep running totals.
  long steps = 0, rhs = 0;
  Check(ERKStepGetNumSteps(impl_->mem, &steps), "ERKStepGetNumSteps");
  Check(ERKStepGetNumRhsEvals(impl_->mem, &rhs), "ERKStepGetNumRhsEvals");
  return {impl_->steps_before_reset + steps, impl_->rhs_before_reset + rhs};
}

}  // namespace uavsec
