// Issue 10's choice of SIMD layer, measured: the same templated kernels of sim/src/kernels.hxx
// (forward dynamics: joint trig with the project's sin/cos, FK, M(q), bias forces, friction,
// the Cholesky solve; and the controller: FK, Jacobian, J'q', the pivoted LU, its condition
// certificate, RNE) for 4 lanes of doubles on AVX2, instantiated on three lane types:
//   lane    the project's Lane<4> on GCC vector extensions (sim/src/lane.hxx), as vssga runs;
//   stdx    std::experimental::simd<double, simd_abi::deduce_t<double, 4>>, GCC 12's TS 2;
//   xsimd   xsimd::batch<double, xsimd::avx2>, libxsimd-dev 8.1.
// The unit is compiled like sim/src/lanes_avx2.cpp (-mavx2, no FMA contraction). Before timing,
// every layer's results must be the same bits as the lane type's (they are the same IEEE
// operations), or the benchmark reports an error. items/s = kernel calls of 4 lanes a second.
// Run: build/default/bench/bench_simd_layer --benchmark_repetitions=3
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <experimental/simd>
#include <random>
#include <xsimd/xsimd.hpp>

#include "kernel_types.hxx"
#include "vssga/sim/puma560.hpp"

// One namespace per layer, as the simulator's instruction-set units do (kernels.hxx).
#define VSSGA_KERNEL_NS bench_lane
#include "kernels.hxx"
#undef VSSGA_KERNEL_NS
#define VSSGA_KERNEL_NS bench_stdx
#define VSSGA_KERNEL_LANE_ADAPTER "simd_layers/stdx_lane.hxx"
#include "kernels.hxx"
#undef VSSGA_KERNEL_NS
#undef VSSGA_KERNEL_LANE_ADAPTER
#define VSSGA_KERNEL_NS bench_xsimd
#define VSSGA_KERNEL_LANE_ADAPTER "simd_layers/xsimd_lane.hxx"
#include "kernels.hxx"
#undef VSSGA_KERNEL_NS
#undef VSSGA_KERNEL_LANE_ADAPTER

namespace {

using namespace vssga::sim::detail;
constexpr int kLanes = 4;
constexpr int kStates = 64;  // states cycled through, so that no call repeats the previous one

/// Joint positions, velocities, torques and task-space gains of kStates x 4 lanes, drawn once.
struct Inputs {
  double q[kStates][6][kLanes], qd[kStates][6][kLanes], tau[kStates][6][kLanes];
  double kv[6][kLanes], kp[6][kLanes];
};

const Inputs& inputs() {
  static const Inputs in = [] {
    Inputs r{};
    std::mt19937_64 rng(10);
    std::uniform_real_distribution<double> angle(-3.0, 3.0), rate(-2.0, 2.0), torque(-50, 50);
    for (int s = 0; s < kStates; ++s)
      for (int j = 0; j < 6; ++j)
        for (int k = 0; k < kLanes; ++k) {
          r.q[s][j][k] = angle(rng);
          r.qd[s][j][k] = rate(rng);
          r.tau[s][j][k] = torque(rng);
        }
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < kLanes; ++k) {
        r.kv[j][k] = 100 + 10 * k;
        r.kp[j][k] = 10000 + 1000 * k;
      }
    return r;
  }();
  return in;
}

const RunInputs& run_inputs() {
  static const KernelModel plant = flatten(vssga::sim::puma560());
  static const RunInputs in = [] {
    RunInputs r{};
    r.plant = &plant;
    r.controller = &plant;
    for (int i = 0; i < 3; ++i) r.orientation[i][i] = 1.0;
    r.min_reciprocal_condition = 1e-8;
    return r;
  }();
  return in;
}

/// Lane k of every value a layer's kernels computed for state s: qdd of forward dynamics, then
/// tau, ||e|| and the singular flag of the controller.
struct Outputs {
  double values[kStates][14][kLanes];
};

/// One layer: its inputs converted to its lane type once (outside the timed loop), its scratch,
/// and the two kernels.
template <class T, class Traits, class Scratch, class ControlScratch>
struct Layer {
  T q[kStates][6], qd[kStates][6], tau[kStates][6], kv[6], kp[6];
  Scratch fd_ws;
  ControlScratch control_ws;

  Layer() {
    const Inputs& in = inputs();
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < kLanes; ++k) {
        for (int s = 0; s < kStates; ++s) {
          Traits::set(q[s][j], k, in.q[s][j][k]);
          Traits::set(qd[s][j], k, in.qd[s][j][k]);
          Traits::set(tau[s][j], k, in.tau[s][j][k]);
        }
        Traits::set(kv[j], k, in.kv[j][k]);
        Traits::set(kp[j], k, in.kp[j][k]);
      }
  }

  /// The kernels at state s; their results into `out` when not null, one of them into `sink`.
  template <class FD, class Control>
  void compute(int s, FD forward_dynamics, Control control, Outputs* out, double& sink) {
    T qdd[6], control_tau[6], error_norm;
    forward_dynamics(run_inputs().plant[0], vssga::sim::FrictionMode::Full, q[s], qd[s], tau[s],
                     fd_ws, qdd);
    const DesiredPoint desired{{0.5, 0.1, 0.3}, {0.1, 0.0, 0.0}, {0.0, 0.2, 0.0}};
    const auto singular =
        control(run_inputs(), q[s], qd[s], desired, kv, kp, control_ws, control_tau, error_norm);
    sink += Traits::get(qdd[0], 0) + Traits::get(control_tau[5], 3);
    if (out == nullptr) return;
    for (int k = 0; k < kLanes; ++k) {
      for (int j = 0; j < 6; ++j) {
        out->values[s][j][k] = Traits::get(qdd[j], k);
        out->values[s][6 + j][k] = Traits::get(control_tau[j], k);
      }
      out->values[s][12][k] = Traits::get(error_norm, k);
      out->values[s][13][k] = Traits::get(singular, k) ? 1.0 : 0.0;
    }
  }
};

#define VSSGA_LAYER(ns, type)                                                                  \
  struct ns##_layer : Layer<ns::type, ns::LaneTraits<ns::type>, ns::DynamicsScratch<ns::type>, \
                            ns::ControllerScratch<ns::type>> {                                 \
    void operator()(int s, Outputs* out, double& sink) {                                       \
      compute(s, ns::forward_dynamics<ns::type>, ns::control<ns::type>, out, sink);            \
    }                                                                                          \
  };
VSSGA_LAYER(bench_lane, Lane<4>)
VSSGA_LAYER(bench_stdx, StdxLane)
VSSGA_LAYER(bench_xsimd, XsimdLane)
#undef VSSGA_LAYER

template <class L>
bool same_bits_as_lane_type() {
  static Outputs reference, mine;
  double sink = 0;
  static bench_lane_layer lane;
  static L layer;
  for (int s = 0; s < kStates; ++s) {
    lane(s, &reference, sink);
    layer(s, &mine, sink);
  }
  return std::memcmp(&reference, &mine, sizeof(Outputs)) == 0;
}

template <class L>
void BM_Kernels(benchmark::State& st) {
  if (!same_bits_as_lane_type<L>()) {
    st.SkipWithError("results differ from the Lane<4> kernels' bits");
    return;
  }
  static L layer;
  double sink = 0;
  int s = 0;
  for (auto _ : st) {
    layer(s, nullptr, sink);
    s = (s + 1) % kStates;
  }
  benchmark::DoNotOptimize(sink);
  st.SetItemsProcessed(st.iterations());
}
BENCHMARK(BM_Kernels<bench_lane_layer>)->Name("BM_ForwardDynamicsAndControl/lane");
BENCHMARK(BM_Kernels<bench_stdx_layer>)->Name("BM_ForwardDynamicsAndControl/stdx");
BENCHMARK(BM_Kernels<bench_xsimd_layer>)->Name("BM_ForwardDynamicsAndControl/xsimd");

}  // namespace

int main(int argc, char** argv) {
  // The unit is AVX2 code: on a machine without it there is nothing to measure.
  if (!__builtin_cpu_supports("avx2")) {
    std::fputs("bench_simd_layer: this CPU has no AVX2; nothing measured\n", stderr);
    return 0;
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
