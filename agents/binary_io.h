#pragma once
// Minimal binary writer/reader for checkpoints: plain values and arrays appended to a byte
// string; every read is bounds-checked and a short input is an error naming what was being
// read, so a truncated checkpoint never loads partially into live state.

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "agents/nn/optim.h"
#include "agents/nn/tape.h"

namespace ocean {

class BinaryWriter {
 public:
  template <class T>
  void put(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    append(&v, sizeof v);
  }
  void put_string(const std::string& s) {
    put<uint64_t>(s.size());
    append(s.data(), s.size());
  }
  template <class T>
  void put_vector(const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put<uint64_t>(v.size());
    append(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void put_matrix(const nn::Matrix<T>& m) {
    put<int64_t>(m.rows());
    put<int64_t>(m.cols());
    append(m.data(), m.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  void append(const void* p, size_t n) {
    if (n > 0) bytes_.append(static_cast<const char*>(p), n);
  }
  std::string bytes_;
};

class BinaryReader {
 public:
  /// Reads from [data, data + size); `source` names the input in errors.
  BinaryReader(const char* data, size_t size, std::string source)
      : p_(data), end_(data + size), source_(std::move(source)) {}

  template <class T>
  T get(const char* what) {
    static_assert(std::is_trivially_copyable_v<T>);
    T v;
    take(&v, sizeof v, what);
    return v;
  }
  std::string get_string(const char* what) {
    const uint64_t n = get<uint64_t>(what);
    check(n, what);
    std::string s(p_, n);
    p_ += n;
    return s;
  }
  template <class T>
  void get_vector(std::vector<T>& v, const char* what) {
    const uint64_t n = get<uint64_t>(what);
    if (n > static_cast<uint64_t>(end_ - p_) / sizeof(T)) fail(what, "truncated");
    v.resize(n);
    take(v.data(), n * sizeof(T), what);
  }
  template <class T>
  void get_matrix(nn::Matrix<T>& m, const char* what) {
    const int64_t r = get<int64_t>(what), c = get<int64_t>(what);
    if (r < 0 || c < 0) fail(what, "bad shape");
    const auto left = static_cast<uint64_t>(end_ - p_) / sizeof(T);
    if (c > 0 && static_cast<uint64_t>(r) > left / static_cast<uint64_t>(c)) fail(what, "truncated");
    m.resize(r, c);
    take(m.data(), m.size() * sizeof(T), what);
  }
  bool done() const { return p_ == end_; }
  [[noreturn]] void fail(const char* what, const std::string& why) const {
    throw std::runtime_error(source_ + ": " + why + " while reading " + what);
  }

 private:
  void check(uint64_t n, const char* what) const {
    if (n > static_cast<uint64_t>(end_ - p_)) fail(what, "truncated");
  }
  void take(void* out, size_t n, const char* what) {
    check(n, what);
    if (n == 0) return;  // an empty vector's data() may be null: memcpy(nullptr, ...) is UB
    std::memcpy(out, p_, n);
    p_ += n;
  }
  const char* p_;
  const char* end_;
  std::string source_;
};

/// Appends parameters (name and value each) / reads them back, checking names and shapes; a
/// mismatch is an error naming the parameter.
inline void put_params(BinaryWriter& out, const nn::ParamList<float>& params) {
  for (const nn::Param<float>* p : params) {
    out.put_string(p->name);
    out.put_matrix(p->value);
  }
}
inline void get_params(BinaryReader& in, const nn::ParamList<float>& params) {
  nn::Mat v;
  for (nn::Param<float>* p : params) {
    if (in.get_string(p->name.c_str()) != p->name) in.fail(p->name.c_str(), "parameter mismatch");
    in.get_matrix(v, p->name.c_str());
    if (v.rows() != p->value.rows() || v.cols() != p->value.cols())
      in.fail(p->name.c_str(), "shape mismatch");
    p->value = v;
  }
}

/// Appends an Adam optimiser's step count and moments / reads them back.
inline void put_adam(BinaryWriter& out, const nn::Adam<float>& adam) {
  out.put<int32_t>(adam.steps());
  for (size_t i = 0; i < adam.first_moments().size(); ++i) {
    out.put_matrix(adam.first_moments()[i]);
    out.put_matrix(adam.second_moments()[i]);
  }
}
inline void get_adam(BinaryReader& in, nn::Adam<float>& adam) {
  adam.set_steps(in.get<int32_t>("optimiser steps"));
  nn::Matrix<float> m;
  for (size_t i = 0; i < adam.first_moments().size(); ++i)
    for (nn::Matrix<float>* moment : {&adam.first_moments()[i], &adam.second_moments()[i]}) {
      in.get_matrix(m, "optimiser moments");
      if (m.rows() != moment->rows() || m.cols() != moment->cols())
        in.fail("optimiser moments", "shape mismatch");
      *moment = m;
    }
}

}  // namespace ocean
