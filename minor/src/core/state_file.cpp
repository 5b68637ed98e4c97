#include "minor/state_file.h"

#include <array>
#include <fstream>
#include <sstream>

#include "minor/atomic_file.h"
#include "minor/binary_codec.h"

namespace minor {

namespace {

bool fail(std::string* error, const std::string& what) {
  if (error)
    *error = what;
  return false;
}

}  // namespace

std::string wrapStatePayload(const std::string& payload) {
  ByteWriter w;
  std::string out(kStateMagic, kStateMagicSize);
  w.u32(kStateFormatVersion);
  w.u64(payload.size());
  out += w.bytes();
  out += payload;
  ByteWriter tail;
  tail.u32(crc32(payload.data(), payload.size()));
  out += tail.bytes();
  return out;
}

bool unwrapStatePayload(const std::string& file, const std::string& name, std::string* payload,
                        std::string* error) {
  if (file.size() < kStateMagicSize || file.compare(0, kStateMagicSize, kStateMagic) != 0)
    return fail(error, name + ": not a minor state file (no MINORSTATE magic)");
  if (file.size() < kStateHeaderSize)
    return fail(error, name + ": truncated (" + std::to_string(file.size()) + " bytes, no header)");
  const std::string header = file.substr(kStateMagicSize, kStateHeaderSize - kStateMagicSize);
  ByteReader r(header);
  const uint32_t version = r.u32();
  const uint64_t length = r.u64();
  if (version != kStateFormatVersion)
    return fail(error, name + ": state format version " + std::to_string(version) +
                           ", this build reads version " + std::to_string(kStateFormatVersion) +
                           " only");
  const uint64_t body = file.size() - kStateHeaderSize;
  if (body < 4 || length != body - 4)
    return fail(error, name + ": " + (body < length + 4 ? "truncated" : "has trailing bytes") +
                           " (" + std::to_string(file.size()) + " bytes, the header says " +
                           std::to_string(kStateHeaderSize + length + 4) + ")");
  ByteReader t(file.substr(kStateHeaderSize + length, 4));
  const uint32_t stored = t.u32();
  const uint32_t actual = crc32(file.data() + kStateHeaderSize, length);
  if (stored != actual) {
    std::ostringstream s;
    s << name << ": checksum mismatch (stored 0x" << std::hex << stored << ", computed 0x" << actual
      << "): the file is damaged";
    return fail(error, s.str());
  }
  *payload = file.substr(kStateHeaderSize, length);
  return true;
}

bool writeStateFile(const std::string& path, const std::string& payload, std::string* error) {
  AtomicFile f(path);
  if (!f.ok())
    return fail(error, f.error());
  const std::string bytes = wrapStatePayload(payload);
  f.stream().write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  return f.commit(error);
}

bool readStateFile(const std::string& path, std::string* payload, std::string* error) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    return fail(error, "cannot open " + path);
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad())
    return fail(error, "cannot read " + path);
  return unwrapStatePayload(s.str(), path, payload, error);
}

}  // namespace minor
