#include "agents/nn/serialize.h"

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <vector>

namespace ocean::nn {
namespace {

constexpr char kMagic[8] = {'O', 'C', 'E', 'A', 'N', 'N', 'N', '1'};

void put_u32(std::ostream& out, uint32_t v) {
  out.write(reinterpret_cast<const char*>(&v), 4);
}

bool get_u32(std::istream& in, uint32_t& v) {
  return static_cast<bool>(in.read(reinterpret_cast<char*>(&v), 4));
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

}  // namespace

template <class T>
void write_params(std::ostream& out, const ParamList<T>& params) {
  out.write(kMagic, sizeof kMagic);
  put_u32(out, static_cast<uint32_t>(params.size()));
  for (const Param<T>* p : params) {
    put_u32(out, static_cast<uint32_t>(p->name.size()));
    out.write(p->name.data(), static_cast<std::streamsize>(p->name.size()));
    put_u32(out, static_cast<uint32_t>(p->value.rows()));
    put_u32(out, static_cast<uint32_t>(p->value.cols()));
    put_u32(out, sizeof(T));
  }
  for (const Param<T>* p : params)
    out.write(reinterpret_cast<const char*>(p->value.data()),
              static_cast<std::streamsize>(p->value.size() * sizeof(T)));
}

template <class T>
void read_params(std::istream& in, const ParamList<T>& params, const std::string& source) {
  char magic[sizeof kMagic];
  if (!in.read(magic, sizeof magic) || std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    fail(source, "not a parameter file (bad magic)");
  uint32_t count = 0;
  if (!get_u32(in, count)) fail(source, "truncated header");
  if (count != params.size())
    fail(source, "holds " + std::to_string(count) + " parameters, expected " +
                     std::to_string(params.size()));
  for (const Param<T>* p : params) {
    uint32_t len = 0, rows = 0, cols = 0, bytes = 0;
    if (!get_u32(in, len) || len > (1u << 16))
      fail(source, "truncated header before '" + p->name + "'");
    std::string name(len, '\0');
    if (!in.read(name.data(), len) || !get_u32(in, rows) || !get_u32(in, cols) ||
        !get_u32(in, bytes))
      fail(source, "truncated header at parameter '" + p->name + "'");
    if (name != p->name)
      fail(source, "parameter '" + name + "' found where '" + p->name + "' was expected");
    if (rows != p->value.rows() || cols != p->value.cols())
      fail(source, "parameter '" + p->name + "' has shape (" + std::to_string(rows) + ", " +
                       std::to_string(cols) + "), expected (" + std::to_string(p->value.rows()) +
                       ", " + std::to_string(p->value.cols()) + ")");
    if (bytes != sizeof(T))
      fail(source, "parameter '" + p->name + "' stores " + std::to_string(bytes) +
                       "-byte values, expected " + std::to_string(sizeof(T)));
  }
  std::vector<Matrix<T>> values;
  values.reserve(params.size());
  for (const Param<T>* p : params) {
    values.emplace_back(p->value.rows(), p->value.cols());
    const auto n = static_cast<std::streamsize>(p->value.size() * sizeof(T));
    if (!in.read(reinterpret_cast<char*>(values.back().data()), n))
      fail(source, "truncated: parameter '" + p->name + "' is missing values (" +
                       std::to_string(in.gcount()) + " of " + std::to_string(n) + " bytes)");
  }
  for (size_t i = 0; i < params.size(); ++i) params[i]->value = std::move(values[i]);
}

void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot open " + tmp + " for writing");
    try {
      write(out);
    } catch (...) {  // the writer failed: nothing half-written stays behind
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.close();
    if (!out) {  // e.g. a full disk: the file it would replace stays as it was
      const int error = errno;
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed (" + std::strerror(error) + ")");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename " + tmp + " into place");
  }
}

template <class T>
void save_params(const std::string& path, const ParamList<T>& params) {
  write_file_atomic(path, [&](std::ostream& out) { write_params(out, params); });
}

template <class T>
void load_params(const std::string& path, const ParamList<T>& params) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open");
  read_params(in, params, path);
}

template void write_params<float>(std::ostream&, const ParamList<float>&);
template void write_params<double>(std::ostream&, const ParamList<double>&);
template void read_params<float>(std::istream&, const ParamList<float>&, const std::string&);
template void read_params<double>(std::istream&, const ParamList<double>&, const std::string&);
template void save_params<float>(const std::string&, const ParamList<float>&);
template void save_params<double>(const std::string&, const ParamList<double>&);
template void load_params<float>(const std::string&, const ParamList<float>&);
template void load_params<double>(const std::string&, const ParamList<double>&);

}  // namespace ocean::nn
