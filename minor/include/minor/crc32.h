// CRC-32 (IEEE 802.3, the polynomial of zlib, PNG and gzip): what the PNG
// writer puts in its chunks and the state file checks its payload with.
#pragma once

#include <cstddef>
#include <cstdint>

namespace minor {

/// CRC-32 of `n` bytes at `data`, continuing from `crc` (0 to start).
uint32_t crc32(const void* data, size_t n, uint32_t crc = 0);

}  // namespace minor
