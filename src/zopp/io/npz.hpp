// SPDX-License-Identifier: MIT
// NumPy's .npz: a zip archive of .npy members ("semantics" is stored as "semantics.npy").
// Written with deflate (as np.savez_compressed) or stored (as np.savez); both are read, zip64
// size fields included (numpy writes them). CRCs are checked on read.
//
// The default deflate level is 1 (fastest): on Occ3D grids it is measured in docs/benchmarks.md
// against zlib's default 6.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "zopp/io/npy.hpp"

namespace zopp::io {

using NpzEntries = std::vector<std::pair<std::string, NpyArray>>;

/// zlib level: 0 stores (np.savez), 1..9 deflate (np.savez_compressed uses 6).
inline constexpr int kNpzDefaultLevel = 1;

/// The bytes of an npz archive of the named arrays, in the given order. Deterministic: the same
/// arrays give the same bytes (fixed timestamps).
[[nodiscard]] std::vector<std::uint8_t> encode_npz(const NpzEntries& arrays,
                                                   int level = kNpzDefaultLevel);

/// Parses npz bytes. Throws std::invalid_argument naming the problem (bad zip structure, CRC
/// mismatch, bad member); read_npz adds the file name.
[[nodiscard]] std::map<std::string, NpyArray> decode_npz(std::span<const std::uint8_t> bytes);

/// encode_npz written atomically.
void write_npz(const std::filesystem::path& path,
               const NpzEntries& arrays,
               int level = kNpzDefaultLevel);
/// Reads an npz file. Throws InputError "FILE: problem".
[[nodiscard]] std::map<std::string, NpyArray> read_npz(const std::filesystem::path& path);

}  // namespace zopp::io
