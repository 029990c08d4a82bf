#pragma once
// Replay storage of one task: transitions kept in the order they were collected, grouped in
// whole trajectories (the local encoder needs them in order), in a ring of fixed capacity that
// drops the oldest trajectory when it is overwritten. Samples are written into caller-owned
// matrices at a row offset, so a meta-batch is filled without allocation.

#include <algorithm>
#include <cstddef>
#include <deque>
#include <span>
#include <vector>

#include "agents/binary_io.h"
#include "agents/nn/rng.h"
#include "agents/nn/tape.h"

namespace ocean {

/// Width of a context row [s, a, r] or [s, a, r, s'].
inline int context_width(int obs_dim, int act_dim, bool with_next_obs) {
  return obs_dim * (with_next_obs ? 2 : 1) + act_dim + 1;
}

/// Writes one context row [obs, action, reward(, next_obs)] into out (context_width floats).
inline void write_context_row(const float* obs, const float* action, float reward,
                              const float* next_obs, int obs_dim, int act_dim, bool with_next_obs,
                              float* out) {
  out = std::copy_n(obs, obs_dim, out);
  out = std::copy_n(action, act_dim, out);
  *out++ = reward;
  if (with_next_obs) std::copy_n(next_obs, obs_dim, out);
}

/// A batch of transitions, one per row: obs (B, obs_dim), act (B, act_dim), reward (B, 1),
/// next_obs (B, obs_dim), terminal (B, 1; 1 when the episode ended in a terminal state).
struct TransitionBatch {
  nn::Mat obs, act, reward, next_obs, terminal;
  nn::Mat task_reward;  // (B, 1): the task's own reward (context features; see ReplayBuffer::add)
  /// Sizes every matrix for `rows` rows (no allocation when the shape is unchanged).
  void resize(int rows, int obs_dim, int act_dim);
  /// Becomes rows[0], rows[1], ... of `from` (every field).
  void gather_rows(const TransitionBatch& from, std::span<const int> rows);
};

/// OCEAN's RL rows (rlkit's `random_batch` with `traj_batch_size`): for each of the
/// trajectories k = 0..lengths.size()-1, stored `length` rows apart from row `first_row` on,
/// `per_trajectory` of its valid steps (0..lengths[k]-1) drawn uniformly with replacement;
/// index gets their rows, trajectory by trajectory. Padding after an early end is never drawn.
void sample_valid_steps(Rng& rng, std::span<const int> lengths, int length, int first_row,
                        int per_trajectory, int* index);

class ReplayBuffer {
 public:
  /// Room for `capacity` transitions (allocated as it fills, never beyond capacity).
  ReplayBuffer(int obs_dim, int act_dim, size_t capacity);

  /// Appends one transition to the open trajectory; `end_of_trajectory` closes it. `reward` is
  /// what the RL learner trains on; `task_reward` the task's own reward, which context rows
  /// carry (they differ when a sparse task trains on a dense shaping, as PEARL's sparse point
  /// robot does).
  void add(const float* obs, const float* act, float reward, const float* next_obs, bool terminal,
           bool end_of_trajectory, float task_reward);
  /// add() with task_reward = reward.
  void add(const float* obs, const float* act, float reward, const float* next_obs, bool terminal,
           bool end_of_trajectory) {
    add(obs, act, reward, next_obs, terminal, end_of_trajectory, reward);
  }
  /// Forgets everything (keeps the memory).
  void clear();

  /// Transitions stored (at most the capacity).
  size_t size() const { return size_; }
  /// Closed trajectories whose first transition is still stored.
  size_t num_trajectories() const { return trajectories_.size(); }
  int obs_dim() const { return obs_dim_; }
  int act_dim() const { return act_dim_; }

  /// Writes `n` transitions drawn uniformly with replacement into rows [row, row + n) of out.
  void sample(Rng& rng, int n, TransitionBatch& out, int row) const;
  /// Writes `n` whole trajectories, drawn uniformly with replacement among the stored ones, in
  /// order, into rows [row, row + n * length) of out, `length` rows each; lengths[k] gets
  /// trajectory k's own length. One that ended early (a terminal state) fills its first rows
  /// and repeats its last transition in the rest. Throws std::logic_error if none is stored or
  /// one is longer than `length`.
  void sample_trajectories(Rng& rng, int n, int length, TransitionBatch& out, int row,
                           int* lengths) const;
  /// Writes `n` context rows [obs, act, task reward] (plus next_obs when `with_next_obs`) drawn
  /// uniformly with replacement into rows [row, row + n) of out, whose width must match.
  void sample_context(Rng& rng, int n, bool with_next_obs, nn::Mat& out, int row) const;
  /// Writes the most recent `n` transitions (oldest first) as context rows, for online
  /// inference during rollouts; n <= size().
  void recent_context(int n, bool with_next_obs, nn::Mat& out, int row) const;
  /// Width of a context row.
  int context_dim(bool with_next_obs) const {
    return context_width(obs_dim_, act_dim_, with_next_obs);
  }

  /// Start (ring index) and length of stored trajectory k, oldest first.
  struct Span {
    size_t start, length;
  };
  const std::deque<Span>& trajectories() const { return trajectories_; }
  /// Copies transition at ring index i into row `row` of out.
  void copy_transition(size_t i, TransitionBatch& out, int row) const;

  /// Appends the whole buffer to a checkpoint / restores it (same dims and capacity).
  void save(BinaryWriter& out) const;
  void load(BinaryReader& in);

 private:
  void write_context(size_t i, bool with_next_obs, nn::Mat& out, int row) const;

  int obs_dim_, act_dim_;
  size_t capacity_;
  size_t next_ = 0, size_ = 0;               // ring write position and fill
  size_t open_start_ = 0, open_length_ = 0;  // the trajectory being written
  std::vector<float> obs_, act_, reward_, next_obs_, terminal_, task_reward_;
  std::deque<Span> trajectories_;
};

}  // namespace ocean
