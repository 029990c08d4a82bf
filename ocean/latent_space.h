#pragma once
// OCEAN's latent spaces (paper Sec. 3.3): a list of blocks, each `groups` independent
// distributions of one family (Gaussian, categorical, Dirichlet, logit-normal) over `dim` numbers.
// A space maps encoder outputs to posterior parameters, combines per-context posteriors into a
// task posterior by a product of experts, samples with reparameterisation, and gives KLs.
//
// Dimension names: T tasks in a meta-batch, n contexts per task, R rows of posteriors,
// out = output_width(), width = sample_width().
//
// Encoder output layout of a block (blocks side by side in spec order):
//   gaussian, logit_normal: [means (groups * dim), raw variances (groups * dim)]
//   categorical:            [logits (groups * dim)]
//   dirichlet:              [raw concentrations (groups * dim)]
// Groups are consecutive runs of `dim` columns in every parameter and in the sample.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean {

enum class LatentFamily { kGaussian, kCategorical, kDirichlet, kLogitNormal };

/// The spec name of a family ("gaussian", "categorical", "dirichlet", "logit_normal").
const char* family_name(LatentFamily family);

/// One block of a latent space.
struct LatentBlock {
  LatentFamily family = LatentFamily::kGaussian;
  int groups = 1;             // independent distributions in the block
  int dim = 1;                // numbers per distribution (the simplex size for all but gaussian)
  double alpha0 = 0.7;        // dirichlet only: prior Dir(alpha0 * 1) (REFERENCE.md section 3)
  double temperature = 0.33;  // categorical only: Gumbel-softmax temperature tau
  double prior_var = 2.5;     // logit_normal only: prior N(0, prior_var) in logit space
  /// Sample width: groups * dim.
  int width() const { return groups * dim; }
  /// Encoder outputs the block reads: 2 * width for gaussian and logit_normal, width otherwise.
  int outputs() const;
};

/// How per-context posteriors are combined (REFERENCE.md section 3): kPlain is PEARL's product
/// of experts, kWeighted OCEAN's product with exponent 1 / n. Dirichlet blocks always use the
/// weighted product (the mean of the alphas): the plain one, Dir(sum_i alpha_i - n + 1), leaves
/// the domain when alphas are below 1.
enum class Product { kPlain, kWeighted };

/// Parameters of one block's distributions as tape nodes, each (R, groups * dim): `a` is the
/// mean (gaussian, logit_normal: in logit space), the log-probabilities (categorical, normalised
/// per group) or the concentrations (dirichlet); `b` is the variance (gaussian, logit_normal)
/// and unused otherwise.
struct BlockParams {
  nn::Var a, b;
};

/// A posterior (or prior) over a whole space: one BlockParams per block, all with `rows` rows.
struct Posterior {
  std::vector<BlockParams> blocks;
  Eigen::Index rows = 0;
};

/// The same parameters as plain numbers (off the tape), for rollouts.
template <class T>
struct PosteriorValue {
  struct Block {
    nn::Matrix<T> a, b;  // (R, groups * dim) each; b empty where unused
  };
  std::vector<Block> blocks;
};

/// Lower clamps on the parameters that softplus produces: variances (REFERENCE.md section 3)
/// and Dirichlet concentrations (our choice: below 1e-3 a Gamma sample is e^(log U / alpha),
/// numerically a point mass, and its implicit gradient ~ 1 / alpha^2 explodes).
inline constexpr double kMinVariance = 1e-7;
inline constexpr double kMinConcentration = 1e-3;

/// The most numbers a latent sample may have (groups * dim of a block, and all blocks'
/// widths together): far above any network here, and far from int overflow.
inline constexpr int kMaxLatentWidth = 1 << 16;

/// How far apart a belief's tasks are: over N tasks' beliefs (each a mean and a variance per
/// sample number, as LatentSpace::moments gives), the variance over tasks of the means summed
/// over numbers, divided by the mean over tasks of the variances summed over numbers. 0 when
/// every task has the same belief (the prior, say); above 1 when the tasks' beliefs sit further
/// apart than each is wide. NaN for fewer than 2 tasks or beliefs of no width.
double belief_spread(const std::vector<std::vector<double>>& means,
                     const std::vector<std::vector<double>>& vars);

/// A composite latent space: blocks side by side.
class LatentSpace {
 public:
  LatentSpace() = default;
  /// Checks every block (std::invalid_argument naming the field, as from_json).
  explicit LatentSpace(std::vector<LatentBlock> blocks);

  /// Reads a spec such as [{"family": "dirichlet", "groups": 2, "dim": 3}]; `where` names the
  /// spec in error messages, e.g. `latent[1].family: unknown family "dirchlet" (...)`.
  static LatentSpace from_json(const nlohmann::json& spec, const std::string& where = "latent");
  /// The spec with every field written out (each family's option included).
  nlohmann::json to_json() const;

  const std::vector<LatentBlock>& blocks() const { return blocks_; }
  /// Encoder outputs per row: the sum of the blocks' outputs().
  int output_width() const { return output_width_; }
  /// Numbers per sample: the sum of the blocks' widths.
  int sample_width() const { return sample_width_; }

  /// Each row its own posterior (the local encoder's per-step posteriors, or per-context ones):
  /// outputs (R, out) -> R posteriors.
  template <class T>
  Posterior per_step(nn::Tape<T>& tape, nn::Var outputs) const;

  /// Task posteriors by a product of experts over each task's n contexts: outputs (T * n, out)
  /// with rows task-major (task t owns rows [t n, (t + 1) n)) -> T posteriors.
  template <class T>
  Posterior product(nn::Tape<T>& tape, nn::Var outputs, int tasks, int contexts,
                    Product how = Product::kWeighted) const;

  /// The prior's parameters as a posterior of `rows` rows: N(0, 1), uniform categoricals,
  /// Dir(alpha0), N(0, prior_var) in logit space.
  template <class T>
  Posterior prior(nn::Tape<T>& tape, Eigen::Index rows = 1) const;

  /// A reparameterised sample per row: (R, width), noise drawn from rng.
  template <class T>
  nn::Var sample(nn::Tape<T>& tape, const Posterior& q, Rng& rng) const;

  /// KL(q || prior) summed over blocks and groups: (R, 1).
  template <class T>
  nn::Var kl_to_prior(nn::Tape<T>& tape, const Posterior& q) const;

  /// KL(q || p) between two posteriors of this space (e.g. the VRNN's q_t and learned prior
  /// p_t; p may have one row, broadcast against q's R): (R, 1).
  template <class T>
  nn::Var kl(nn::Tape<T>& tape, const Posterior& q, const Posterior& p) const;

  /// Copies a posterior's parameters off the tape.
  template <class T>
  PosteriorValue<T> values(const nn::Tape<T>& tape, const Posterior& q) const;
  /// The prior's parameters, one row.
  template <class T>
  PosteriorValue<T> prior_values() const;
  /// Samples without a tape (rollouts): z is resized to (R, width) and filled; no allocation
  /// when z already has that shape.
  template <class T>
  void sample(const PosteriorValue<T>& q, Rng& rng, nn::Matrix<T>& z) const;
  /// The mean and variance of each of a posterior's sample numbers (width each) at `row`:
  /// gaussian (mu, sigma^2); dirichlet (alpha_i / A, m_i (1 - m_i) / (A + 1)); categorical the
  /// category's (p_i, p_i (1 - p_i)), not its relaxed sample's; logit_normal in logit space.
  template <class T>
  void moments(const PosteriorValue<T>& q, Eigen::Index row, std::vector<double>& mean,
               std::vector<double>& var) const;

  /// Dirichlet blocks draw their Gammas by the inverse CDF of one uniform each instead of
  /// Marsaglia-Tsang: slower, but with the generator's state fixed the sample is then a smooth
  /// function of alpha whose derivative is the implicit gradient (for finite-difference checks).
  void set_inverse_cdf_gammas(bool on) { inverse_cdf_gammas_ = on; }

 private:
  std::vector<LatentBlock> blocks_;
  bool inverse_cdf_gammas_ = false;
  int output_width_ = 0;
  int sample_width_ = 0;
};

}  // namespace ocean
