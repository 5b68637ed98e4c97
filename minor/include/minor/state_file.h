// The container of a saved state: a magic, a format version, the payload's
// length, the payload, and a CRC-32 of the payload written last. A reader checks
// all of them before it hands the payload on, so a file of another version, a
// truncated one or one with any byte changed is refused with a message.
//
// Layout (little-endian):
//   bytes 0..9    "MINORSTATE"
//   bytes 10..13  uint32 format version (kStateFormatVersion)
//   bytes 14..21  uint64 payload length n
//   n bytes       payload (slam_state.h)
//   4 bytes       uint32 CRC-32 (IEEE 802.3, as zlib and PNG) of the payload
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "minor/crc32.h"

namespace minor {

constexpr char kStateMagic[] = "MINORSTATE";
constexpr size_t kStateMagicSize = 10;
constexpr size_t kStateHeaderSize = kStateMagicSize + 4 + 8;
/// Bumped whenever the payload's layout or meaning changes; a file of another
/// version is refused, never guessed at.
constexpr uint32_t kStateFormatVersion = 1;

/// The whole file's bytes for `payload`.
std::string wrapStatePayload(const std::string& payload);
/// Checks magic, version, length and checksum of a whole file's bytes; fills
/// `payload` only when all agree. `name` names the file in messages.
bool unwrapStatePayload(const std::string& file, const std::string& name, std::string* payload,
                        std::string* error);

/// Writes `payload` wrapped, atomically (a reader never sees half a file, and a
/// failed write leaves the previous file).
bool writeStateFile(const std::string& path, const std::string& payload, std::string* error);
/// Reads and checks a state file (unwrapStatePayload).
bool readStateFile(const std::string& path, std::string* payload, std::string* error);

}  // namespace minor
