#include "core/estimation/imu_covariance_step.hpp"

#include <cstring>
#include <stdexcept>

namespace plumbline::estimation {
namespace {

using Eigen::Vector3d;

constexpr int kStride = kImuCovarianceStride;

// Two or four doubles as one vector (GCC/Clang vector extension): SSE2 or NEON for pairs, AVX2 for
// quadruples where the function is compiled for it; lowered to narrower or scalar code elsewhere.
typedef double Pair __attribute__((vector_size(16)));
typedef double Quad __attribute__((vector_size(32)));

// By reference, never by value: a quadruple passed by value outside AVX code would change the ABI.
template <typename P>
[[gnu::always_inline]] inline void load(P& v, const double* p) {
  std::memcpy(&v, p, sizeof(P));
}
template <typename P>
[[gnu::always_inline]] inline void store(double* p, const P& v) {
  std::memcpy(p, &v, sizeof(P));
}

// Covariance with the rotation error on the left, by 3 x 3 blocks (0 rotation, 1 velocity, 2 position,
// 3 accelerometer bias, 4 gyroscope bias). The error-state transition is
//   F = [ I        0    0  0  D ]
//       [ hat(c)   I    0  D  0 ]
//       [ hat(e)   I dt I  K  0 ]
//       [ 0        0    0  I  0 ]
//       [ 0        0    0  0  I ]
// (the right-error form's Exp^T, -dR hat(Jl a) dt and -dR hat(N a) dt^2 conjugated by dR; its -Jr dt
// rotated by the new dR is D), and the noise input G Q G^T is var_g D D^T on the rotation block,
// var_a [D; K] [D; K]^T on velocity-position, var_int I on position and the random walks on the bias
// blocks. With Sxx = S, Sxb = X, Sbb = diag(var_ba I, var_bg I), F = [I + L, Fxb; 0, I] and
// Qb = diag((var_ba + var_a) I, (var_bg + var_g) I) (the white noises enter through Fxb's columns too):
//   X' = Z + Fxb Sbb,  Z = (I + L) X,
//   S' = S + V + V^T + L V^T + W + W^T + var_int I_p,  V = L S,  W = M Fxb^T,  M = Z + Fxb Qb / 2
// ((I + L) S (I + L)^T = S + V + V^T + L S L^T, and Z Fxb^T + Fxb Z^T + Fxb (Sbb + Qb) Fxb^T =
// W + W^T). S being symmetric, V^T = S L^T and W are combinations of the columns of S and M: whole
// columns of packets (tests: equal to the dense right-error formula to 1e-12).
template <typename P>
[[gnu::always_inline]] inline void covariance_step(const ImuCovarianceStepInputs& in, double* S, double* X) {
  constexpr int n = sizeof(P) / sizeof(double);
  constexpr int packets = (9 + n - 1) / n;  // a column's packets, its last one reaching into the padding
  static_assert(packets * n <= kStride);
  const double dt = in.dt;
  const Vector3d& c = in.c;
  const Vector3d& e = in.e;
  const double* d = in.D;  // D(r, k) = d[r + 3 k]
  const double* kk = in.K;
  // Z = (I + L) X column by column (in registers), M = Z + Fxb Qb / 2 and X' = Z + Fxb Sbb from it.
  alignas(32) double M[6 * kStride];
  for (int q = 0; q < 6; ++q) {
    double* x = X + kStride * q;
    double* m = M + kStride * q;
    double z[9];
    z[0] = x[0];
    z[1] = x[1];
    z[2] = x[2];
    z[3] = x[3] + (c[1] * x[2] - c[2] * x[1]);
    z[4] = x[4] + (c[2] * x[0] - c[0] * x[2]);
    z[5] = x[5] + (c[0] * x[1] - c[1] * x[0]);
    z[6] = x[6] + dt * x[3] + (e[1] * x[2] - e[2] * x[1]);
    z[7] = x[7] + dt * x[4] + (e[2] * x[0] - e[0] * x[2]);
    z[8] = x[8] + dt * x[5] + (e[0] * x[1] - e[1] * x[0]);
    if (q < 3) {  // accelerometer bias: Fxb's column block is [0; D; K]
      for (int r = 0; r < 3; ++r) {
        m[r] = z[r];
        x[r] = z[r];
        m[3 + r] = z[3 + r] + in.h_acc * d[r + 3 * q];
        x[3 + r] = z[3 + r] + in.var_ba * d[r + 3 * q];
        m[6 + r] = z[6 + r] + in.h_acc * kk[r + 3 * q];
        x[6 + r] = z[6 + r] + in.var_ba * kk[r + 3 * q];
      }
    } else {  // gyroscope bias: [D; 0; 0]
      for (int r = 0; r < 3; ++r) {
        m[r] = z[r] + in.h_rot * d[r + 3 * (q - 3)];
        x[r] = z[r] + in.var_bg * d[r + 3 * (q - 3)];
      }
      for (int r = 3; r < 9; ++r) {
        m[r] = z[r];
        x[r] = z[r];
      }
    }
    for (int r = 9; r < kStride; ++r) m[r] = 0.0;
  }
  // U = V^T + W by whole columns: V^T's column 3 + m is sum_k hat(c)_mk S_k (6 + m: dt S_{3+m} +
  // sum_k hat(e)_mk S_k), its first three columns zero; W's columns are [M_g D^T, M_a D^T, M_a K^T].
  alignas(32) double U[9 * kStride];
  alignas(32) double Vt[6 * kStride];  // V^T's columns 3..8
  for (int p = 0; p < packets; ++p) {
    const int r = n * p;
    P s0, s1, s2, s3, s4, s5;
    load(s0, S + r);
    load(s1, S + kStride + r);
    load(s2, S + 2 * kStride + r);
    load(s3, S + 3 * kStride + r);
    load(s4, S + 4 * kStride + r);
    load(s5, S + 5 * kStride + r);
    store(Vt + r, c[1] * s2 - c[2] * s1);
    store(Vt + kStride + r, c[2] * s0 - c[0] * s2);
    store(Vt + 2 * kStride + r, c[0] * s1 - c[1] * s0);
    store(Vt + 3 * kStride + r, dt * s3 + (e[1] * s2 - e[2] * s1));
    store(Vt + 4 * kStride + r, dt * s4 + (e[2] * s0 - e[0] * s2));
    store(Vt + 5 * kStride + r, dt * s5 + (e[0] * s1 - e[1] * s0));
  }
  // L V^T (symmetric) lives in rows 3..8 of columns 3..8 (L's first block row and V^T's first three
  // columns are zero); half of it joins U there, so that S' = S + (U + U^T) + var_int I_p, element by
  // element the same sum for (i, j) and (j, i): exactly symmetric as S is.
  const double hdt = 0.5 * dt;
  const Vector3d hc = 0.5 * c;
  const Vector3d he = 0.5 * e;
  auto half_lvt = [&](const double* v, double* h) {  // rows 3..8 of (L V^T) / 2 for the V^T column v
    h[0] = hc[1] * v[2] - hc[2] * v[1];
    h[1] = hc[2] * v[0] - hc[0] * v[2];
    h[2] = hc[0] * v[1] - hc[1] * v[0];
    h[3] = hdt * v[3] + (he[1] * v[2] - he[2] * v[1]);
    h[4] = hdt * v[4] + (he[2] * v[0] - he[0] * v[2]);
    h[5] = hdt * v[5] + (he[0] * v[1] - he[1] * v[0]);
  };
  // Rows 3..8 as a column's packets, zero elsewhere, built in registers.
  auto as_packets = [](const double* h, P* out) {
    for (int p = 0; p < packets; ++p) {
      P v = {};
      for (int l = 0; l < n; ++l) {
        const int row = n * p + l;
        if (row >= 3 && row <= 8) v[l] = h[row - 3];
      }
      out[p] = v;
    }
  };
  const double* Ma0 = M;
  const double* Ma1 = M + kStride;
  const double* Ma2 = M + 2 * kStride;
  const double* Mg0 = M + 3 * kStride;
  const double* Mg1 = M + 4 * kStride;
  const double* Mg2 = M + 5 * kStride;
  for (int j = 0; j < 3; ++j) {
    const double dj0 = d[j];
    const double dj1 = d[j + 3];
    const double dj2 = d[j + 6];
    const double kj0 = kk[j];
    const double kj1 = kk[j + 3];
    const double kj2 = kk[j + 6];
    double h[6];
    P hv[packets];
    P hp[packets];
    half_lvt(Vt + kStride * j, h);
    as_packets(h, hv);
    half_lvt(Vt + kStride * (3 + j), h);
    as_packets(h, hp);
    for (int p = 0; p < packets; ++p) {
      const int r = n * p;
      P ma0, ma1, ma2, mg0, mg1, mg2, vv, vp;
      load(ma0, Ma0 + r);
      load(ma1, Ma1 + r);
      load(ma2, Ma2 + r);
      load(mg0, Mg0 + r);
      load(mg1, Mg1 + r);
      load(mg2, Mg2 + r);
      load(vv, Vt + kStride * j + r);
      load(vp, Vt + kStride * (3 + j) + r);
      store(U + kStride * j + r, dj0 * mg0 + dj1 * mg1 + dj2 * mg2);
      store(U + kStride * (3 + j) + r, (vv + hv[p]) + (dj0 * ma0 + dj1 * ma1 + dj2 * ma2));
      store(U + kStride * (6 + j) + r, (vp + hp[p]) + (kj0 * ma0 + kj1 * ma1 + kj2 * ma2));
    }
  }
  // By packets of rows 0..7 (U^T's packet gathered from a row of U), row 8 alone.
  for (int j = 0; j < 9; ++j) {
    double* sj = S + kStride * j;
    const double* uj = U + kStride * j;
    int i = 0;
    for (; i + n <= 8; i += n) {
      P s, u;
      P ut = {};
      load(s, sj + i);
      load(u, uj + i);
      for (int l = 0; l < n; ++l) ut[l] = U[j + kStride * (i + l)];
      s += u + ut;
      store(sj + i, s);
    }
    for (; i < 9; ++i) sj[i] += uj[i] + U[j + kStride * i];
  }
  for (int i = 6; i < 9; ++i) S[i + kStride * i] += in.var_int;
}

void step_portable(const ImuCovarianceStepInputs& in, double* S, double* X) {
  covariance_step<Pair>(in, S, X);
}

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#define PLUMBLINE_IMU_COVARIANCE_AVX2 1
__attribute__((target("avx2"))) void step_avx2(const ImuCovarianceStepInputs& in, double* S, double* X) {
  covariance_step<Quad>(in, S, X);
}
#endif

using StepFunction = void (*)(const ImuCovarianceStepInputs&, double*, double*);

StepFunction fastest_step() {
#ifdef PLUMBLINE_IMU_COVARIANCE_AVX2
  if (__builtin_cpu_supports("avx2")) return step_avx2;
#endif
  return step_portable;
}

}  // namespace

bool imu_covariance_path_available(ImuCovariancePath path) {
  switch (path) {
    case ImuCovariancePath::kPortable:
      return true;
    case ImuCovariancePath::kAvx2:
#ifdef PLUMBLINE_IMU_COVARIANCE_AVX2
      return __builtin_cpu_supports("avx2");
#else
      return false;
#endif
  }
  return false;
}

void imu_covariance_step(const ImuCovarianceStepInputs& in, double* S, double* X) {
  static const StepFunction step = fastest_step();
  step(in, S, X);
}

void imu_covariance_step(const ImuCovarianceStepInputs& in, double* S, double* X, ImuCovariancePath path) {
  if (!imu_covariance_path_available(path)) {
    throw std::invalid_argument("imu_covariance_step: the AVX2 path is not available on this processor");
  }
#ifdef PLUMBLINE_IMU_COVARIANCE_AVX2
  if (path == ImuCovariancePath::kAvx2) {
    step_avx2(in, S, X);
    return;
  }
#endif
  step_portable(in, S, X);
}

}  // namespace plumbline::estimation
