#include "agents/replay_buffer.h"

#include <algorithm>
#include <stdexcept>

namespace ocean {

void TransitionBatch::resize(int rows, int obs_dim, int act_dim) {
  obs.resize(rows, obs_dim);
  act.resize(rows, act_dim);
  reward.resize(rows, 1);
  next_obs.resize(rows, obs_dim);
  terminal.resize(rows, 1);
  task_reward.resize(rows, 1);
}

void TransitionBatch::gather_rows(const TransitionBatch& from, std::span<const int> rows) {
  resize(int(rows.size()), int(from.obs.cols()), int(from.act.cols()));
  // Row-major: each row is contiguous, so plain copies (Eigen's row blocks cost more per call).
  const Eigen::Index O = obs.cols(), A = act.cols();
  for (size_t r = 0; r < rows.size(); ++r) {
    const Eigen::Index i = Eigen::Index(r), f = rows[r];
    std::copy_n(&from.obs(f, 0), O, &obs(i, 0));
    std::copy_n(&from.act(f, 0), A, &act(i, 0));
    std::copy_n(&from.next_obs(f, 0), O, &next_obs(i, 0));
    reward(i, 0) = from.reward(f, 0);
    terminal(i, 0) = from.terminal(f, 0);
    task_reward(i, 0) = from.task_reward(f, 0);
  }
}

ReplayBuffer::ReplayBuffer(int obs_dim, int act_dim, size_t capacity)
    : obs_dim_(obs_dim), act_dim_(act_dim), capacity_(capacity) {
  if (capacity == 0) throw std::invalid_argument("ReplayBuffer: capacity must be positive");
}

void ReplayBuffer::add(const float* obs, const float* act, float reward, const float* next_obs,
                       bool terminal, bool end_of_trajectory, float task_reward) {
  const size_t i = next_;
  if (size_ < capacity_ && i == obs_.size() / obs_dim_) {  // still growing
    obs_.insert(obs_.end(), obs, obs + obs_dim_);
    act_.insert(act_.end(), act, act + act_dim_);
    next_obs_.insert(next_obs_.end(), next_obs, next_obs + obs_dim_);
    reward_.push_back(reward);
    task_reward_.push_back(task_reward);
    terminal_.push_back(terminal ? 1.f : 0.f);
  } else {
    std::copy(obs, obs + obs_dim_, obs_.begin() + i * obs_dim_);
    std::copy(act, act + act_dim_, act_.begin() + i * act_dim_);
    std::copy(next_obs, next_obs + obs_dim_, next_obs_.begin() + i * obs_dim_);
    reward_[i] = reward;
    task_reward_[i] = task_reward;
    terminal_[i] = terminal ? 1.f : 0.f;
    // Overwriting the first transition of the oldest trajectory drops it.
    if (!trajectories_.empty() && trajectories_.front().start == i) trajectories_.pop_front();
  }
  if (open_length_ == 0) open_start_ = i;
  ++open_length_;
  next_ = (i + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  if (end_of_trajectory) {
    if (open_length_ <= capacity_) trajectories_.push_back({open_start_, open_length_});
    open_length_ = 0;
  }
}

void ReplayBuffer::clear() {
  obs_.clear();
  act_.clear();
  reward_.clear();
  task_reward_.clear();
  next_obs_.clear();
  terminal_.clear();
  trajectories_.clear();
  next_ = size_ = open_start_ = open_length_ = 0;
}

void ReplayBuffer::copy_transition(size_t i, TransitionBatch& out, int row) const {
  out.obs.row(row) = Eigen::Map<const Eigen::RowVectorXf>(&obs_[i * obs_dim_], obs_dim_);
  out.act.row(row) = Eigen::Map<const Eigen::RowVectorXf>(&act_[i * act_dim_], act_dim_);
  out.next_obs.row(row) = Eigen::Map<const Eigen::RowVectorXf>(&next_obs_[i * obs_dim_], obs_dim_);
  out.reward(row, 0) = reward_[i];
  out.task_reward(row, 0) = task_reward_[i];
  out.terminal(row, 0) = terminal_[i];
}

void ReplayBuffer::sample(Rng& rng, int n, TransitionBatch& out, int row) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample: the buffer is empty");
  for (int k = 0; k < n; ++k) copy_transition(rng.below(size_), out, row + k);
}

void ReplayBuffer::sample_trajectories(Rng& rng, int n, int length, TransitionBatch& out, int row,
                                       int* lengths) const {
  if (trajectories_.empty())
    throw std::logic_error("ReplayBuffer::sample_trajectories: no stored trajectory");
  for (int k = 0; k < n; ++k) {
    const Span& s = trajectories_[rng.below(trajectories_.size())];
    if (s.length > size_t(length))
      throw std::logic_error("ReplayBuffer::sample_trajectories: a stored trajectory has " +
                             std::to_string(s.length) + " transitions, more than " +
                             std::to_string(length));
    // An early termination fills its first rows; its last transition repeats in the rest.
    for (int t = 0; t < length; ++t)
      copy_transition((s.start + std::min(size_t(t), s.length - 1)) % capacity_, out,
                      row + k * length + t);
    lengths[k] = int(s.length);
  }
}

void sample_valid_steps(Rng& rng, std::span<const int> lengths, int length, int first_row,
                        int per_trajectory, int* index) {
  for (size_t k = 0; k < lengths.size(); ++k) {
    if (lengths[k] < 1 || lengths[k] > length)
      throw std::logic_error("sample_valid_steps: a trajectory length is out of range");
    const int start = first_row + int(k) * length;
    for (int m = 0; m < per_trajectory; ++m)
      *index++ = start + int(rng.below(uint64_t(lengths[k])));
  }
}

void ReplayBuffer::write_context(size_t i, bool with_next_obs, nn::Mat& out, int row) const {
  write_context_row(&obs_[i * obs_dim_], &act_[i * act_dim_], task_reward_[i],
                    &next_obs_[i * obs_dim_], obs_dim_, act_dim_, with_next_obs, &out(row, 0));
}

void ReplayBuffer::sample_context(Rng& rng, int n, bool with_next_obs, nn::Mat& out,
                                  int row) const {
  if (size_ == 0) throw std::logic_error("ReplayBuffer::sample_context: the buffer is empty");
  if (out.cols() != context_dim(with_next_obs))
    throw std::invalid_argument("ReplayBuffer::sample_context: output has the wrong width");
  for (int k = 0; k < n; ++k) write_context(rng.below(size_), with_next_obs, out, row + k);
}

void ReplayBuffer::recent_context(int n, bool with_next_obs, nn::Mat& out, int row) const {
  if (static_cast<size_t>(n) > size_)
    throw std::invalid_argument("ReplayBuffer::recent_context: not enough transitions");
  for (int k = 0; k < n; ++k) {
    const size_t i = (next_ + capacity_ - n + k) % capacity_;
    write_context(i, with_next_obs, out, row + k);
  }
}

void ReplayBuffer::save(BinaryWriter& out) const {
  out.put<int32_t>(obs_dim_);
  out.put<int32_t>(act_dim_);
  out.put<uint64_t>(capacity_);
  out.put<uint64_t>(next_);
  out.put<uint64_t>(size_);
  out.put<uint64_t>(open_start_);
  out.put<uint64_t>(open_length_);
  out.put_vector(obs_);
  out.put_vector(act_);
  out.put_vector(reward_);
  out.put_vector(task_reward_);
  out.put_vector(next_obs_);
  out.put_vector(terminal_);
  out.put<uint64_t>(trajectories_.size());
  for (const Span& s : trajectories_) {
    out.put<uint64_t>(s.start);
    out.put<uint64_t>(s.length);
  }
}

void ReplayBuffer::load(BinaryReader& in) {
  if (in.get<int32_t>("replay obs_dim") != obs_dim_ ||
      in.get<int32_t>("replay act_dim") != act_dim_ ||
      in.get<uint64_t>("replay capacity") != capacity_)
    in.fail("replay buffer", "dimensions or capacity differ from the configuration");
  ReplayBuffer b(obs_dim_, act_dim_, capacity_);
  b.next_ = in.get<uint64_t>("replay position");
  b.size_ = in.get<uint64_t>("replay size");
  b.open_start_ = in.get<uint64_t>("replay open trajectory");
  b.open_length_ = in.get<uint64_t>("replay open trajectory");
  in.get_vector(b.obs_, "replay observations");
  in.get_vector(b.act_, "replay actions");
  in.get_vector(b.reward_, "replay rewards");
  in.get_vector(b.task_reward_, "replay task rewards");
  in.get_vector(b.next_obs_, "replay next observations");
  in.get_vector(b.terminal_, "replay terminals");
  // The invariants add() keeps; a checkpoint that breaks one would index out of bounds later.
  const size_t n = b.size_;
  if (n > capacity_ || b.next_ >= capacity_ || (n < capacity_ && b.next_ != n) ||
      b.open_start_ >= capacity_ || b.open_length_ > n || b.reward_.size() != n ||
      b.task_reward_.size() != n || b.terminal_.size() != n ||
      b.obs_.size() != n * size_t(obs_dim_) || b.next_obs_.size() != n * size_t(obs_dim_) ||
      b.act_.size() != n * size_t(act_dim_))
    in.fail("replay buffer", "inconsistent sizes");
  const uint64_t count = in.get<uint64_t>("replay trajectories");
  for (uint64_t k = 0; k < count; ++k) {
    const uint64_t start = in.get<uint64_t>("replay trajectory");
    const uint64_t length = in.get<uint64_t>("replay trajectory");
    if (start >= n || length == 0 || length > n) in.fail("replay trajectory", "out of range");
    b.trajectories_.push_back({start, length});
  }
  *this = std::move(b);
}

}  // namespace ocean
