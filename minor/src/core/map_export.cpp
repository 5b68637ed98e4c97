#include "minor/map_export.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

namespace minor {

DenseMap exportGrid(const OccupancyGrid& grid, int margin) {
  DenseMap m;
  m.resolution = grid.resolution();
  int x0, y0, x1, y1;
  if (!grid.bounds(&x0, &y0, &x1, &y1)) {
    m.width = m.height = 1;
    m.occupancy.assign(1, -1);
    m.raw.assign(1, kCellUnknown);
    m.observed.assign(1, 0);
    return m;
  }
  // Shrink the tile-aligned box to the cells actually observed.
  int ox0 = x1, oy0 = y1, ox1 = x0, oy1 = y0;
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if (grid.observed(x, y)) {
        ox0 = std::min(ox0, x);
        oy0 = std::min(oy0, y);
        ox1 = std::max(ox1, x);
        oy1 = std::max(oy1, y);
      }
  if (ox0 > ox1) {
    ox0 = ox1 = x0;
    oy0 = oy1 = y0;
  }
  ox0 -= margin;
  oy0 -= margin;
  ox1 += margin;
  oy1 += margin;
  m.width = ox1 - ox0 + 1;
  m.height = oy1 - oy0 + 1;
  m.origin_x = ox0 * m.resolution;
  m.origin_y = oy0 * m.resolution;
  const size_t n = static_cast<size_t>(m.width) * m.height;
  m.occupancy.assign(n, -1);
  m.raw.assign(n, kCellUnknown);
  m.observed.assign(n, 0);
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x) {
      const size_t i = static_cast<size_t>(y) * m.width + x;
      if (!grid.observed(x + ox0, y + oy0))
        continue;
      m.raw[i] = grid.value(x + ox0, y + oy0);
      m.observed[i] = 1;
      m.occupancy[i] = occupancyPercent(m.raw[i]);
    }
  return m;
}

namespace {

bool fail(std::string* error, const std::string& what) {
  if (error)
    *error = what;
  return false;
}

std::string baseName(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

// --- a minimal PNG writer: zlib "stored" blocks need no compressor library ---
uint32_t crc32(const uint8_t* data, size_t n, uint32_t crc = 0) {
  static std::array<uint32_t, 256> table = [] {
    std::array<uint32_t, 256> t{};
    for (uint32_t i = 0; i < 256; ++i) {
      uint32_t c = i;
      for (int k = 0; k < 8; ++k)
        c = (c & 1) ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  crc = ~crc;
  for (size_t i = 0; i < n; ++i)
    crc = table[(crc ^ data[i]) & 0xFF] ^ (crc >> 8);
  return ~crc;
}

void put32(std::vector<uint8_t>* v, uint32_t x) {
  for (int s = 24; s >= 0; s -= 8)
    v->push_back(static_cast<uint8_t>(x >> s));
}

void chunk(std::ofstream& f, const char* type, const std::vector<uint8_t>& data) {
  std::vector<uint8_t> buf;
  put32(&buf, static_cast<uint32_t>(data.size()));
  buf.insert(buf.end(), type, type + 4);
  buf.insert(buf.end(), data.begin(), data.end());
  put32(&buf, crc32(buf.data() + 4, buf.size() - 4));
  f.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
}

bool writeRgbPng(const std::string& path, int w, int h, const std::vector<uint8_t>& rgb,
                 std::string* error) {
  std::ofstream f(path, std::ios::binary);
  if (!f)
    return fail(error, "cannot open " + path + " for writing");
  const uint8_t sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  f.write(reinterpret_cast<const char*>(sig), 8);
  std::vector<uint8_t> ihdr;
  put32(&ihdr, static_cast<uint32_t>(w));
  put32(&ihdr, static_cast<uint32_t>(h));
  ihdr.insert(ihdr.end(), {8, 2, 0, 0, 0});  // 8-bit RGB
  chunk(f, "IHDR", ihdr);
  std::vector<uint8_t> raw;
  raw.reserve(static_cast<size_t>(h) * (3 * w + 1));
  for (int y = 0; y < h; ++y) {
    raw.push_back(0);  // filter: none
    raw.insert(raw.end(), rgb.begin() + static_cast<long>(y) * 3 * w,
               rgb.begin() + static_cast<long>(y + 1) * 3 * w);
  }
  std::vector<uint8_t> z = {0x78, 0x01};
  uint32_t a = 1, b = 0;
  for (uint8_t c : raw) {
    a = (a + c) % 65521;
    b = (b + a) % 65521;
  }
  for (size_t pos = 0; pos < raw.size() || pos == 0;) {
    const size_t len = std::min<size_t>(65535, raw.size() - pos);
    const bool last = pos + len >= raw.size();
    z.push_back(last ? 1 : 0);
    z.push_back(static_cast<uint8_t>(len & 0xFF));
    z.push_back(static_cast<uint8_t>(len >> 8));
    z.push_back(static_cast<uint8_t>(~len & 0xFF));
    z.push_back(static_cast<uint8_t>((~len >> 8) & 0xFF));
    z.insert(z.end(), raw.begin() + static_cast<long>(pos),
             raw.begin() + static_cast<long>(pos + len));
    pos += len;
    if (last)
      break;
  }
  put32(&z, (b << 16) | a);
  chunk(f, "IDAT", z);
  chunk(f, "IEND", {});
  return f.good() ? true : fail(error, "write error on " + path);
}

}  // namespace

bool saveMapServerFiles(const DenseMap& map, const std::string& base, const SaveThresholds& t,
                        std::string* error) {
  const std::string pgm = base + ".pgm", yaml = base + ".yaml";
  std::ofstream f(pgm, std::ios::binary);
  if (!f)
    return fail(error, "cannot open " + pgm + " for writing");
  f << "P5\n# CREATOR: minor " << map.resolution << " m/pix\n"
    << map.width << " " << map.height << "\n255\n";
  std::vector<char> row(static_cast<size_t>(map.width));
  for (int y = map.height - 1; y >= 0; --y) {  // PGM rows run top (max y) to bottom
    for (int x = 0; x < map.width; ++x) {
      const int v = map.occupancy[static_cast<size_t>(y) * map.width + x];
      row[x] = static_cast<char>(v >= 0 && v <= t.free ? 254 : (v >= t.occupied ? 0 : 205));
    }
    f.write(row.data(), static_cast<std::streamsize>(row.size()));
  }
  if (!f.good())
    return fail(error, "write error on " + pgm);
  std::ofstream y(yaml);
  if (!y)
    return fail(error, "cannot open " + yaml + " for writing");
  char buf[512];
  std::snprintf(buf, sizeof(buf),
                "image: %s\nresolution: %.6f\norigin: [%.6f, %.6f, 0.000000]\nnegate: 0\n"
                "occupied_thresh: 0.65\nfree_thresh: 0.196\n\n",
                baseName(pgm).c_str(), map.resolution, map.origin_x, map.origin_y);
  y << buf;
  return y.good() ? true : fail(error, "write error on " + yaml);
}

bool savePng(const DenseMap& map, const std::string& path,
             const std::vector<std::pair<double, double>>& trajectory, std::string* error) {
  const int w = map.width, h = map.height;
  std::vector<uint8_t> rgb(static_cast<size_t>(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int v = map.occupancy[static_cast<size_t>(y) * w + x];
      const uint8_t g = v < 0 ? 205 : static_cast<uint8_t>(255 - (v * 255) / 100);
      uint8_t* px = &rgb[(static_cast<size_t>(h - 1 - y) * w + x) * 3];
      px[0] = px[1] = px[2] = g;
    }
  for (const auto& p : trajectory) {
    const int x = static_cast<int>(std::floor((p.first - map.origin_x) / map.resolution));
    const int y = static_cast<int>(std::floor((p.second - map.origin_y) / map.resolution));
    if (x < 0 || y < 0 || x >= w || y >= h)
      continue;
    uint8_t* px = &rgb[(static_cast<size_t>(h - 1 - y) * w + x) * 3];
    px[0] = 220;
    px[1] = 20;
    px[2] = 20;
  }
  return writeRgbPng(path, w, h, rgb, error);
}

// MINORGRID1 layout (little-endian): 10-byte magic "MINORGRID1", int32 width,
// int32 height, float64 resolution, float64 origin_x, float64 origin_y, then
// width*height uint16 cell values (row 0 at origin_y), then width*height bytes of
// the observed mask (0 or 1).
bool saveRawGrid(const DenseMap& map, const std::string& path, std::string* error) {
  std::ofstream f(path, std::ios::binary);
  if (!f)
    return fail(error, "cannot open " + path + " for writing");
  const int32_t wh[2] = {map.width, map.height};
  const double geo[3] = {map.resolution, map.origin_x, map.origin_y};
  f.write("MINORGRID1", 10);
  f.write(reinterpret_cast<const char*>(wh), sizeof(wh));
  f.write(reinterpret_cast<const char*>(geo), sizeof(geo));
  f.write(reinterpret_cast<const char*>(map.raw.data()),
          static_cast<std::streamsize>(map.raw.size() * sizeof(uint16_t)));
  f.write(reinterpret_cast<const char*>(map.observed.data()),
          static_cast<std::streamsize>(map.observed.size()));
  return f.good() ? true : fail(error, "write error on " + path);
}

bool loadRawGrid(const std::string& path, DenseMap* map, std::string* error) {
  std::ifstream f(path, std::ios::binary);
  if (!f)
    return fail(error, "cannot open " + path);
  char magic[10];
  int32_t wh[2];
  double geo[3];
  f.read(magic, 10);
  f.read(reinterpret_cast<char*>(wh), sizeof(wh));
  f.read(reinterpret_cast<char*>(geo), sizeof(geo));
  if (!f || std::memcmp(magic, "MINORGRID1", 10) != 0 || wh[0] <= 0 || wh[1] <= 0)
    return fail(error, path + ": not a MINORGRID1 file");
  DenseMap m;
  m.width = wh[0];
  m.height = wh[1];
  m.resolution = geo[0];
  m.origin_x = geo[1];
  m.origin_y = geo[2];
  const size_t n = static_cast<size_t>(m.width) * m.height;
  m.raw.resize(n);
  m.observed.resize(n);
  f.read(reinterpret_cast<char*>(m.raw.data()), static_cast<std::streamsize>(n * sizeof(uint16_t)));
  f.read(reinterpret_cast<char*>(m.observed.data()), static_cast<std::streamsize>(n));
  if (!f)
    return fail(error, path + ": truncated");
  m.occupancy.resize(n);
  for (size_t i = 0; i < n; ++i)
    m.occupancy[i] = m.observed[i] ? occupancyPercent(m.raw[i]) : -1;
  *map = std::move(m);
  return true;
}

}  // namespace minor
