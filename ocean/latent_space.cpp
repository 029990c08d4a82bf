#include "ocean/latent_space.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "agents/dist/categorical.h"
#include "agents/dist/dirichlet.h"
#include "agents/dist/gamma.h"
#include "agents/dist/logit_normal.h"
#include "agents/dist/normal.h"

namespace ocean {

using nn::Matrix;
using nn::Tape;
using nn::Var;
using json = nlohmann::json;

namespace {

// Added to each context's categorical probabilities before the product takes their log, as
// OCEAN's code (eps 1e-11).
constexpr double kCategoricalFloor = 1e-11;

constexpr LatentFamily kFamilies[] = {LatentFamily::kGaussian, LatentFamily::kCategorical,
                                      LatentFamily::kDirichlet, LatentFamily::kLogitNormal};

bool is_gaussian_like(LatentFamily f) {
  return f == LatentFamily::kGaussian || f == LatentFamily::kLogitNormal;
}

// The family-specific option key of a block, or nullptr.
const char* option_key(LatentFamily f) {
  switch (f) {
    case LatentFamily::kDirichlet:
      return "alpha0";
    case LatentFamily::kCategorical:
      return "temperature";
    case LatentFamily::kLogitNormal:
      return "prior_var";
    case LatentFamily::kGaussian:
      break;
  }
  return nullptr;
}

[[noreturn]] void fail(const std::string& field, const std::string& message) {
  throw std::invalid_argument(field + ": " + message);
}

void check(const LatentBlock& b, const std::string& where) {
  if (b.groups < 1) fail(where + ".groups", "must be >= 1, got " + std::to_string(b.groups));
  if (b.dim < 1) fail(where + ".dim", "must be >= 1, got " + std::to_string(b.dim));
  if (int64_t(b.groups) * b.dim > kMaxLatentWidth)  // (once a signed overflow in width())
    fail(where, "groups * dim = " + std::to_string(int64_t(b.groups) * b.dim) + ", more than " +
                    std::to_string(kMaxLatentWidth));
  if (b.family != LatentFamily::kGaussian && b.dim < 2)
    fail(where + ".dim", std::string("must be >= 2 for family ") + family_name(b.family) +
                             " (a simplex), got " + std::to_string(b.dim));
  if (!(b.alpha0 > 0)) fail(where + ".alpha0", "must be > 0");
  if (!(b.temperature > 0)) fail(where + ".temperature", "must be > 0");
  if (!(b.prior_var > 0)) fail(where + ".prior_var", "must be > 0");
}

int read_int(const json& j, const std::string& field) {
  if (!j.is_number_integer()) fail(field, "expected an integer, got " + j.dump());
  const auto v = j.get<long long>();  // an unsigned value past int64 wraps: checked as is
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max() ||
      (j.is_number_unsigned() &&
       j.get<unsigned long long>() > unsigned(std::numeric_limits<int>::max())))
    fail(field, "out of range: " + j.dump());
  return static_cast<int>(v);
}

double read_number(const json& j, const std::string& field) {
  if (!j.is_number()) fail(field, "expected a number, got " + j.dump());
  return j.get<double>();
}

// The largest finite T: the open upper end of the lower clamps.
template <class T>
T big() {
  return std::numeric_limits<T>::max();
}

}  // namespace

const char* family_name(LatentFamily family) {
  switch (family) {
    case LatentFamily::kGaussian:
      return "gaussian";
    case LatentFamily::kCategorical:
      return "categorical";
    case LatentFamily::kDirichlet:
      return "dirichlet";
    case LatentFamily::kLogitNormal:
      return "logit_normal";
  }
  return "?";
}

int LatentBlock::outputs() const {
  return is_gaussian_like(family) ? 2 * width() : width();
}

LatentSpace::LatentSpace(std::vector<LatentBlock> blocks) : blocks_(std::move(blocks)) {
  if (blocks_.empty()) fail("latent", "no blocks (at least one is needed)");
  int64_t width = 0;
  for (size_t i = 0; i < blocks_.size(); ++i) {
    check(blocks_[i], "latent[" + std::to_string(i) + "]");
    width += blocks_[i].width();
    if (width > kMaxLatentWidth)
      fail("latent", "the blocks' widths sum to more than " + std::to_string(kMaxLatentWidth));
    output_width_ += blocks_[i].outputs();
    sample_width_ += blocks_[i].width();
  }
}

LatentSpace LatentSpace::from_json(const json& spec, const std::string& where) {
  if (!spec.is_array()) fail(where, "expected a list of blocks, got " + spec.dump());
  if (spec.empty()) fail(where, "no blocks (at least one is needed)");
  std::vector<LatentBlock> blocks;
  for (size_t i = 0; i < spec.size(); ++i) {
    const std::string at = where + "[" + std::to_string(i) + "]";
    const json& j = spec[i];
    if (!j.is_object()) fail(at, "expected an object, got " + j.dump());
    LatentBlock b;
    if (!j.contains("family")) fail(at + ".family", "missing");
    const json& f = j.at("family");
    if (!f.is_string()) fail(at + ".family", "expected a string, got " + f.dump());
    bool known = false;
    for (LatentFamily family : kFamilies) {
      if (f.get<std::string>() == family_name(family)) {
        b.family = family;
        known = true;
      }
    }
    if (!known)
      fail(at + ".family", "unknown family " + f.dump() +
                               " (expected gaussian, categorical, dirichlet, logit_normal)");
    if (!j.contains("dim")) fail(at + ".dim", "missing");
    const char* option = option_key(b.family);
    for (const auto& [key, value] : j.items()) {
      const std::string field = at + "." + key;
      if (key == "family") continue;
      if (key == "groups") {
        b.groups = read_int(value, field);
      } else if (key == "dim") {
        b.dim = read_int(value, field);
      } else if (key == "alpha0" || key == "temperature" || key == "prior_var") {
        if (option == nullptr || key != option)
          fail(field, "not an option of family " + std::string(family_name(b.family)));
        const double v = read_number(value, field);
        (key == "alpha0" ? b.alpha0 : key == "temperature" ? b.temperature : b.prior_var) = v;
      } else {
        fail(field, "unknown key (expected family, groups, dim" +
                        (option ? std::string(", ") + option : std::string()) + ")");
      }
    }
    check(b, at);
    blocks.push_back(b);
  }
  return LatentSpace(std::move(blocks));
}

json LatentSpace::to_json() const {
  json spec = json::array();
  for (const LatentBlock& b : blocks_) {
    json j = {{"family", family_name(b.family)}, {"groups", b.groups}, {"dim", b.dim}};
    if (b.family == LatentFamily::kDirichlet) j["alpha0"] = b.alpha0;
    if (b.family == LatentFamily::kCategorical) j["temperature"] = b.temperature;
    if (b.family == LatentFamily::kLogitNormal) j["prior_var"] = b.prior_var;
    spec.push_back(j);
  }
  return spec;
}

template <class T>
Posterior LatentSpace::per_step(Tape<T>& tape, Var outputs) const {
  const Eigen::Index cols = tape.value(outputs).cols();
  if (cols != output_width_)
    throw std::invalid_argument("latent space: encoder outputs have " + std::to_string(cols) +
                                " columns, the space needs " + std::to_string(output_width_));
  Posterior q;
  q.rows = tape.value(outputs).rows();
  Eigen::Index start = 0;
  for (const LatentBlock& b : blocks_) {
    const int w = b.width();
    BlockParams p;
    switch (b.family) {
      case LatentFamily::kGaussian:
      case LatentFamily::kLogitNormal:
        p.a = tape.slice_cols(outputs, start, w);
        p.b = tape.clamp(tape.softplus(tape.slice_cols(outputs, start + w, w)), T(kMinVariance),
                         big<T>());
        break;
      case LatentFamily::kCategorical:
        p.a = dist::group_log_softmax(tape, tape.slice_cols(outputs, start, w), b.dim);
        break;
      case LatentFamily::kDirichlet:
        p.a = tape.clamp(tape.softplus(tape.slice_cols(outputs, start, w)), T(kMinConcentration),
                         big<T>());
        break;
    }
    q.blocks.push_back(p);
    start += b.outputs();
  }
  return q;
}

template <class T>
Posterior LatentSpace::product(Tape<T>& tape, Var outputs, int tasks, int contexts,
                               Product how) const {
  const Eigen::Index rows = tape.value(outputs).rows();
  if (tasks < 1 || contexts < 1 || rows != static_cast<Eigen::Index>(tasks) * contexts)
    throw std::invalid_argument("latent space: " + std::to_string(rows) +
                                " rows of encoder outputs are not " + std::to_string(tasks) +
                                " tasks x " + std::to_string(contexts) + " contexts");
  const Posterior each = per_step(tape, outputs);  // T * n rows
  // Sums over each task's contexts as one product with a (T, T * n) block of ones.
  Matrix<T> ones = Matrix<T>::Zero(tasks, rows);
  for (int t = 0; t < tasks; ++t) ones.row(t).segment(t * contexts, contexts).setOnes();
  const Var pool = tape.input(ones);
  const T n = static_cast<T>(contexts);
  const bool weighted = how == Product::kWeighted;
  Posterior q;
  q.rows = tasks;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const LatentBlock& b = blocks_[k];
    const BlockParams& e = each.blocks[k];
    BlockParams p;
    switch (b.family) {
      case LatentFamily::kGaussian:
      case LatentFamily::kLogitNormal: {
        // REFERENCE.md section 3: sigma^2 = 1 / sum_i 1 / sigma_i^2 (times n when weighted),
        // mu = (1 / sum_i 1 / sigma_i^2) sum_i mu_i / sigma_i^2 in both.
        const Var precision = tape.div(tape.fill(1, 1, T(1)), e.b);          // (T*n, w)
        const Var total = tape.matmul(pool, precision);                      // (T, w)
        const Var plain = tape.div(tape.fill(1, 1, T(1)), total);            // (T, w)
        p.a = tape.mul(plain, tape.matmul(pool, tape.mul(e.a, precision)));  // (T, w)
        p.b = weighted ? tape.affine(plain, n) : plain;
        break;
      }
      case LatentFamily::kCategorical: {
        // normalise(exp(sum_i log(p_i + 1e-11))), or of the mean of the logs when weighted
        // (REFERENCE.md section 3): the floor keeps one context from outweighing about 25 nats
        // of the others' evidence.
        const Var floored = tape.log(tape.affine(tape.exp(e.a), T(1), T(kCategoricalFloor)));
        const Var logs = tape.matmul(pool, floored);  // (T, w)
        p.a = dist::group_log_softmax(tape, weighted ? tape.affine(logs, T(1) / n) : logs, b.dim);
        break;
      }
      case LatentFamily::kDirichlet:
        // The weighted product prod_i Dir(alpha_i)^(1/n) is Dir(mean_i alpha_i) (paper Sec. 3.3).
        p.a = tape.affine(tape.matmul(pool, e.a), T(1) / n);
        break;
    }
    q.blocks.push_back(p);
  }
  return q;
}

template <class T>
Posterior LatentSpace::prior(Tape<T>& tape, Eigen::Index rows) const {
  Posterior q;
  q.rows = rows;
  for (const LatentBlock& b : blocks_) {
    const int w = b.width();
    BlockParams p;
    switch (b.family) {
      case LatentFamily::kGaussian:
        p.a = tape.fill(rows, w, T(0));
        p.b = tape.fill(rows, w, T(1));
        break;
      case LatentFamily::kLogitNormal:
        p.a = tape.fill(rows, w, T(0));
        p.b = tape.fill(rows, w, static_cast<T>(b.prior_var));
        break;
      case LatentFamily::kCategorical:
        p.a = tape.fill(rows, w, static_cast<T>(-std::log(b.dim)));
        break;
      case LatentFamily::kDirichlet:
        p.a = tape.fill(rows, w, static_cast<T>(b.alpha0));
        break;
    }
    q.blocks.push_back(p);
  }
  return q;
}

template <class T>
Var LatentSpace::sample(Tape<T>& tape, const Posterior& q, Rng& rng) const {
  std::vector<Var> parts;
  parts.reserve(blocks_.size());
  Matrix<T> noise;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const LatentBlock& b = blocks_[k];
    const BlockParams& p = q.blocks[k];
    switch (b.family) {
      case LatentFamily::kGaussian:
        dist::fill_normal(noise, q.rows, b.width(), rng);
        parts.push_back(dist::normal_rsample(tape, p.a, p.b, noise));
        break;
      case LatentFamily::kLogitNormal:
        dist::fill_normal(noise, q.rows, b.width(), rng);
        parts.push_back(dist::logit_normal_rsample(tape, p.a, p.b, noise, b.dim));
        break;
      case LatentFamily::kCategorical:
        dist::fill_gumbel(noise, q.rows, b.width(), rng);
        parts.push_back(
            dist::gumbel_softmax(tape, p.a, noise, static_cast<T>(b.temperature), b.dim));
        break;
      case LatentFamily::kDirichlet:
        if (inverse_cdf_gammas_) {
          const Matrix<T> alpha = tape.value(p.a);
          noise.resize(alpha.rows(), alpha.cols());
          for (Eigen::Index i = 0; i < alpha.size(); ++i)
            noise.data()[i] = static_cast<T>(
                dist::gamma_log_quantile(double(alpha.data()[i]), rng.uniform_open()));
          parts.push_back(dist::dirichlet_rsample(tape, p.a, noise, b.dim));
        } else {
          parts.push_back(dist::dirichlet_rsample(tape, p.a, rng, b.dim));
        }
        break;
    }
  }
  return parts.size() == 1 ? parts[0] : tape.concat(parts);
}

template <class T>
Var LatentSpace::kl_to_prior(Tape<T>& tape, const Posterior& q) const {
  Var total;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const LatentBlock& b = blocks_[k];
    const BlockParams& p = q.blocks[k];
    Var kl;
    switch (b.family) {
      case LatentFamily::kGaussian:
        kl = dist::normal_kl_to_centered(tape, p.a, p.b);
        break;
      case LatentFamily::kLogitNormal:
        kl = dist::normal_kl_to_centered(tape, p.a, p.b, static_cast<T>(b.prior_var));
        break;
      case LatentFamily::kCategorical:
        kl = dist::categorical_kl_uniform(tape, p.a, b.dim);
        break;
      case LatentFamily::kDirichlet:
        kl =
            dist::dirichlet_kl(tape, p.a, tape.fill(1, b.width(), static_cast<T>(b.alpha0)), b.dim);
        break;
    }
    total = k == 0 ? kl : tape.add(total, kl);
  }
  return total;
}

template <class T>
Var LatentSpace::kl(Tape<T>& tape, const Posterior& q, const Posterior& p) const {
  Var total;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const LatentBlock& b = blocks_[k];
    const BlockParams& x = q.blocks[k];
    const BlockParams& y = p.blocks[k];
    Var kl;
    switch (b.family) {
      case LatentFamily::kGaussian:
      case LatentFamily::kLogitNormal:
        kl = dist::normal_kl(tape, x.a, x.b, y.a, y.b);
        break;
      case LatentFamily::kCategorical:
        kl = dist::categorical_kl(tape, x.a, y.a);
        break;
      case LatentFamily::kDirichlet:
        kl = dist::dirichlet_kl(tape, x.a, y.a, b.dim);
        break;
    }
    total = k == 0 ? kl : tape.add(total, kl);
  }
  return total;
}

template <class T>
PosteriorValue<T> LatentSpace::values(const Tape<T>& tape, const Posterior& q) const {
  PosteriorValue<T> v;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    typename PosteriorValue<T>::Block block;
    block.a = tape.value(q.blocks[k].a);
    if (is_gaussian_like(blocks_[k].family)) block.b = tape.value(q.blocks[k].b);
    v.blocks.push_back(std::move(block));
  }
  return v;
}

template <class T>
PosteriorValue<T> LatentSpace::prior_values() const {
  Tape<T> tape;
  return values(tape, prior(tape, 1));
}

template <class T>
void LatentSpace::sample(const PosteriorValue<T>& q, Rng& rng, Matrix<T>& z) const {
  const Eigen::Index rows = q.blocks.empty() ? 0 : q.blocks[0].a.rows();
  z.resize(rows, sample_width_);
  Eigen::Index start = 0;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const LatentBlock& b = blocks_[k];
    const auto& p = q.blocks[k];
    for (Eigen::Index r = 0; r < rows; ++r) {
      for (int g = 0; g < b.groups; ++g) {
        const Eigen::Index c0 = g * b.dim;
        auto out = z.row(r).segment(start + c0, b.dim);
        // Unnormalised logs (simplex families) or the sample itself (gaussian).
        for (int i = 0; i < b.dim; ++i) {
          const Eigen::Index c = c0 + i;
          switch (b.family) {
            case LatentFamily::kGaussian:
            case LatentFamily::kLogitNormal:
              out(i) = p.a(r, c) + std::sqrt(p.b(r, c)) * static_cast<T>(rng.normal());
              break;
            case LatentFamily::kCategorical:
              out(i) = (p.a(r, c) - static_cast<T>(std::log(-std::log(rng.uniform_open())))) /
                       static_cast<T>(b.temperature);
              break;
            case LatentFamily::kDirichlet:
              out(i) = static_cast<T>(dist::gamma_log_sample(static_cast<double>(p.a(r, c)), rng));
              break;
          }
        }
        if (b.family != LatentFamily::kGaussian) {  // softmax of the logs onto the simplex
          out.array() = (out.array() - out.maxCoeff()).exp();
          out /= out.sum();
        }
      }
    }
    start += b.width();
  }
}

template <class T>
void LatentSpace::moments(const PosteriorValue<T>& q, Eigen::Index row, std::vector<double>& mean,
                          std::vector<double>& var) const {
  mean.assign(size_t(sample_width_), 0.0);
  var.assign(size_t(sample_width_), 0.0);
  Eigen::Index start = 0;
  for (size_t k = 0; k < blocks_.size(); ++k) {
    const LatentBlock& b = blocks_[k];
    const auto& p = q.blocks[k];
    for (int g = 0; g < b.groups; ++g) {
      const Eigen::Index c0 = g * b.dim;
      double total = 0;  // dirichlet: A, the group's concentration
      if (b.family == LatentFamily::kDirichlet)
        for (int i = 0; i < b.dim; ++i) total += double(p.a(row, c0 + i));
      for (int i = 0; i < b.dim; ++i) {
        const Eigen::Index c = c0 + i;
        const size_t j = size_t(start + c);
        switch (b.family) {
          case LatentFamily::kGaussian:
          case LatentFamily::kLogitNormal:
            mean[j] = double(p.a(row, c));
            var[j] = double(p.b(row, c));
            break;
          case LatentFamily::kCategorical:
            mean[j] = std::exp(double(p.a(row, c)));
            var[j] = mean[j] * (1 - mean[j]);
            break;
          case LatentFamily::kDirichlet:
            mean[j] = double(p.a(row, c)) / total;
            var[j] = mean[j] * (1 - mean[j]) / (total + 1);
            break;
        }
      }
    }
    start += b.width();
  }
}

double belief_spread(const std::vector<std::vector<double>>& means,
                     const std::vector<std::vector<double>>& vars) {
  const size_t n = means.size();
  if (n < 2 || vars.size() != n || means[0].empty()) return std::nan("");
  const size_t width = means[0].size();
  double between = 0, within = 0;
  for (size_t j = 0; j < width; ++j) {
    double sum = 0, sq = 0;
    for (size_t i = 0; i < n; ++i) {
      sum += means[i][j];
      within += vars[i][j] / double(n);
    }
    const double m = sum / double(n);
    for (size_t i = 0; i < n; ++i) sq += (means[i][j] - m) * (means[i][j] - m);
    between += sq / double(n);
  }
  return between / within;
}

#define OCEAN_LATENT_INSTANTIATE(T)                                                          \
  template Posterior LatentSpace::per_step<T>(Tape<T>&, Var) const;                          \
  template Posterior LatentSpace::product<T>(Tape<T>&, Var, int, int, Product) const;        \
  template Posterior LatentSpace::prior<T>(Tape<T>&, Eigen::Index) const;                    \
  template Var LatentSpace::sample<T>(Tape<T>&, const Posterior&, Rng&) const;               \
  template Var LatentSpace::kl_to_prior<T>(Tape<T>&, const Posterior&) const;                \
  template Var LatentSpace::kl<T>(Tape<T>&, const Posterior&, const Posterior&) const;       \
  template PosteriorValue<T> LatentSpace::values<T>(const Tape<T>&, const Posterior&) const; \
  template PosteriorValue<T> LatentSpace::prior_values<T>() const;                           \
  template void LatentSpace::sample<T>(const PosteriorValue<T>&, Rng&, Matrix<T>&) const;    \
  template void LatentSpace::moments<T>(const PosteriorValue<T>&, Eigen::Index,              \
                                        std::vector<double>&, std::vector<double>&) const;
OCEAN_LATENT_INSTANTIATE(float)
OCEAN_LATENT_INSTANTIATE(double)
#undef OCEAN_LATENT_INSTANTIATE

}  // namespace ocean
