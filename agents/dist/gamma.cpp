#include "agents/dist/gamma.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace ocean::dist {

namespace {

// A number and its derivative with respect to alpha (forward-mode differentiation).
struct Dual {
  double v, d;
};
Dual operator+(Dual a, Dual b) {
  return {a.v + b.v, a.d + b.d};
}
Dual operator*(Dual a, Dual b) {
  return {a.v * b.v, a.d * b.v + a.v * b.d};
}
Dual operator*(double s, Dual a) {
  return {s * a.v, s * a.d};
}
Dual inverse(Dual a) {
  return {1.0 / a.v, -a.d / (a.v * a.v)};
}

constexpr int kMaxIterations = 100000;
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kTiny = 1e-300;  // Lentz's guard against division by zero

// Whether the increment of a dual sum (or factor) is below rounding in both value and derivative.
bool converged(Dual step, Dual total) {
  return std::abs(step.v) <= kEps * std::abs(total.v) &&
         std::abs(step.d) <= kEps * std::abs(total.d) + kTiny;
}

// S(alpha, z) = sum_{n >= 0} z^n / ((alpha + 1) ... (alpha + n)), so that
// P = z^alpha e^-z / Gamma(alpha + 1) * S (NR 6.2.5). Used for z < alpha + 1.
Dual series(double alpha, double z) {
  Dual term{1.0, 0.0};
  Dual sum = term;
  for (int n = 1; n < kMaxIterations; ++n) {
    term = term * (z * inverse(Dual{alpha + n, 1.0}));
    sum = sum + term;
    if (converged(term, sum)) break;
  }
  return sum;
}

// H(alpha, z) = 1 / (z + 1 - alpha - 1 (1 - alpha) / (z + 3 - alpha - 2 (2 - alpha) / ...)), so
// that Q = z^alpha e^-z / Gamma(alpha) * H (NR 6.2.7, modified Lentz). Used for z >= alpha + 1.
Dual continued_fraction(double alpha, double z) {
  auto guard = [](Dual x) { return std::abs(x.v) < kTiny ? Dual{kTiny, 0.0} : x; };
  Dual b{z + 1.0 - alpha, -1.0};
  Dual c{1.0 / kTiny, 0.0};
  Dual d = inverse(guard(b));
  Dual h = d;
  for (int i = 1; i < kMaxIterations; ++i) {
    const Dual an{-i * (i - alpha), static_cast<double>(i)};
    b = b + Dual{2.0, 0.0};
    d = inverse(guard(an * d + b));
    c = guard(b + an * inverse(c));
    const Dual delta = d * c;
    h = h * delta;
    // log H = sum log delta: stop when delta's contribution to log H and to its derivative,
    // delta.d / delta.v, are below rounding (relative to the derivative so far, floored at 1).
    if (converged(Dual{delta.v - 1.0, delta.d}, Dual{1.0, std::max(1.0, std::abs(h.d / h.v))}))
      break;
  }
  return h;
}

bool use_series(double alpha, double z) {
  return z < alpha + 1.0;
}

}  // namespace

double gamma_cdf(double alpha, double z) {
  if (z <= 0) return 0.0;
  const double log_z = std::log(z);
  if (use_series(alpha, z))
    return std::exp(alpha * log_z - z - std::lgamma(alpha + 1.0)) * series(alpha, z).v;
  return 1.0 - std::exp(alpha * log_z - z - std::lgamma(alpha)) * continued_fraction(alpha, z).v;
}

double gamma_cdf_dalpha(double alpha, double z) {
  const double log_z = std::log(z);
  if (use_series(alpha, z)) {
    const Dual s = series(alpha, z);
    return std::exp(alpha * log_z - z - std::lgamma(alpha + 1.0)) *
           (s.d + s.v * (log_z - nn::digamma(alpha + 1.0)));
  }
  const Dual h = continued_fraction(alpha, z);
  return -std::exp(alpha * log_z - z - std::lgamma(alpha)) *
         (h.d + h.v * (log_z - nn::digamma(alpha)));
}

double gamma_dlogz_dalpha(double alpha, double log_z) {
  // z dF/dz = z^alpha e^-z / Gamma(alpha) is the continued fraction's prefactor and alpha times
  // the series' prefactor, so both cancel out of -(dF/dalpha) / (z dF/dz).
  const double z = std::exp(log_z);
  if (use_series(alpha, z)) {
    const Dual s = series(alpha, z);
    return -(s.d + s.v * (log_z - nn::digamma(alpha + 1.0))) / alpha;
  }
  const Dual h = continued_fraction(alpha, z);
  return h.d + h.v * (log_z - nn::digamma(alpha));
}

double gamma_log_quantile(double alpha, double u) {
  // Bracket log z: F is increasing in z; the lower end is where z^alpha / Gamma(alpha + 1) (an
  // upper bound on F for small z) falls below u, the upper end far in the right tail.
  double lo = (std::log(u) + std::lgamma(alpha + 1.0)) / alpha - 1.0;
  double hi = std::log(alpha + 40.0 * std::sqrt(alpha) + 40.0);
  while (gamma_cdf(alpha, std::exp(lo)) > u) lo -= 1.0;
  while (gamma_cdf(alpha, std::exp(hi)) < u) hi += 1.0;
  for (int i = 0; i < 200 && hi - lo > 4 * kEps * std::max(1.0, std::abs(lo)); ++i) {
    const double mid = 0.5 * (lo + hi);
    (gamma_cdf(alpha, std::exp(mid)) < u ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

double gamma_log_sample(double alpha, Rng& rng) {
  double log_boost = 0.0;
  if (alpha < 1.0) {
    log_boost = std::log(rng.uniform_open()) / alpha;
    alpha += 1.0;
  }
  const double d = alpha - 1.0 / 3.0;
  const double c = 1.0 / std::sqrt(9.0 * d);
  for (;;) {
    double x, v;
    do {
      x = rng.normal();
      v = 1.0 + c * x;
    } while (v <= 0.0);
    const double log_v = 3.0 * std::log(v);
    v = v * v * v;
    if (std::log(rng.uniform_open()) < 0.5 * x * x + d - d * v + d * log_v)
      return std::log(d) + log_v + log_boost;
  }
}

template <class T>
Var gamma_rsample(Tape<T>& tape, Var alpha, const Matrix<T>& log_z) {
  const Matrix<T>& a = tape.value(alpha);
  Matrix<T> z(a.rows(), a.cols()), dz(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double lz = static_cast<double>(log_z.data()[i]);
    const double zi = std::exp(lz);
    z.data()[i] = static_cast<T>(zi);
    dz.data()[i] = static_cast<T>(zi * gamma_dlogz_dalpha(static_cast<double>(a.data()[i]), lz));
  }
  return tape.pointwise(alpha, z, dz);
}

template <class T>
Var gamma_rsample(Tape<T>& tape, Var alpha, Rng& rng) {
  const Matrix<T>& a = tape.value(alpha);
  Matrix<T> log_z(a.rows(), a.cols());
  for (Eigen::Index i = 0; i < a.size(); ++i)
    log_z.data()[i] = static_cast<T>(gamma_log_sample(static_cast<double>(a.data()[i]), rng));
  return gamma_rsample(tape, alpha, log_z);
}

template Var gamma_rsample<float>(Tape<float>&, Var, const Matrix<float>&);
template Var gamma_rsample<double>(Tape<double>&, Var, const Matrix<double>&);
template Var gamma_rsample<float>(Tape<float>&, Var, Rng&);
template Var gamma_rsample<double>(Tape<double>&, Var, Rng&);

}  // namespace ocean::dist
