#pragma once
// Save and load named parameter sets. Format (little-endian): the magic "OCEANNN1", u32 count,
// then per parameter u32 name length, name, u32 rows, u32 cols, u32 bytes per value; then all
// values, parameter after parameter, row-major. Loading checks every name, shape and length
// before it changes anything: a truncated or mismatched file is an error naming the parameter.

#include <functional>
#include <iosfwd>
#include <string>

#include "agents/nn/tape.h"

namespace ocean::nn {

/// Writes the parameters' values to a stream.
template <class T>
void write_params(std::ostream& out, const ParamList<T>& params);
/// Reads values written by write_params into `params` (same names, shapes and order), all or
/// nothing; `source` names the input in error messages. Throws std::runtime_error.
template <class T>
void read_params(std::istream& in, const ParamList<T>& params, const std::string& source);

/// write_params to `path` atomically (a temporary file, then rename).
template <class T>
void save_params(const std::string& path, const ParamList<T>& params);
/// read_params from `path`.
template <class T>
void load_params(const std::string& path, const ParamList<T>& params);

/// Writes a file atomically: `write` fills a temporary file beside `path`, which then replaces
/// `path` by rename, so a reader sees the old file or the new one, never half of one.
void write_file_atomic(const std::string& path, const std::function<void(std::ostream&)>& write);

}  // namespace ocean::nn
